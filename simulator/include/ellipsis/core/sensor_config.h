// The typed `sensor:` section of a render config (docs/sensor.md lists every key with its unit
// and default; sensor_config.cpp is where each is parsed and validated). `model: ideal` (the
// default) leaves the radiometric bins untouched; `model: spad` turns them into photon counts
// through the temporal response, a photon scale, background, dead time / pile-up, afterpulsing
// and Poisson counting (render/sensor_model.h).
//
// Units: everything on the histogram's axis (kernel widths, tail, dead time, afterpulse delays,
// bin widths of a measured response) is metres of optical path, like the bins. Laser and detector
// figures quoted in datasheets keep their SI units: pulse energy J, wavelength m, repetition rate
// Hz, exposure s, dark-count rate Hz, areas m^2.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "ellipsis/core/config_node.h"
#include "ellipsis/core/error.h"
#include "ellipsis/core/yaml_writer.h"

namespace ellipsis {

enum class SensorModelKind { Ideal, Spad };
enum class ResponseShape { Gaussian, GaussianExp, File };
enum class ResponseAlign { Peak, Mean, Start };

// Laser pulse (x) detector jitter, a kernel over path length with unit integral.
struct TemporalResponseConfig {
  ResponseShape shape = ResponseShape::Gaussian;
  double fwhm = 0.02;          // metres: FWHM of the gaussian part (gaussian, gaussian_exp)
  double tail = 0.01;          // metres: mean of the exponential diffusion tail (gaussian_exp)
  double tail_fraction = 1.0;  // share of detections that go through the tail (gaussian_exp)
  // shape: file. A measured impulse response: a text file of one number per line ('#' starts a
  // comment) or an HDF5 file with `dataset`; samples are integrals over consecutive bins of
  // `bin_width` metres (an HDF5 dataset may carry it as attribute `bin_width`).
  std::filesystem::path file;
  std::string dataset = "irf";
  double bin_width = 0.0;  // metres; 0: from the HDF5 attribute (required for text files)
  ResponseAlign align = ResponseAlign::Peak;  // which point of the response sits at zero delay
  double start = 0.0;    // align: start, path offset of the first sample's start (metres)
  SourceLocation where;  // of the section, for errors found when the file is read
};

enum class PhotonScaleKind { Peak, PerPoint, Laser };

// From the unit-energy radiometric H to expected detected signal photons.
struct PhotonsConfig {
  PhotonScaleKind kind = PhotonScaleKind::Peak;
  double peak = 1000.0;    // expected signal counts in the capture's brightest bin
  double per_point = 0.0;  // or: expected signal counts per scan point (mean over pairs)
  // or: the physical budget (per pair: photons per pulse x pulses x efficiency x the wall spot's
  // radiance collected by the aperture, A_spot cos_out A_aperture / d^2; docs/sensor.md).
  double pulse_energy = 0.0;    // J per laser pulse
  double wavelength = 532e-9;   // m
  double efficiency = 0.3;      // photon detection efficiency x optics transmission
  double aperture_area = 5e-4;  // m^2, collecting lens
  double spot_area = 1e-6;      // m^2, the patch of wall one SPAD pixel sees
};

struct PulsesConfig {
  double repetition_rate = 10e6;  // Hz
  double exposure = 0.0;          // s per scan point (pair); 0: `count` gives the pulses
  double count = 0.0;             // laser pulses per scan point; 0: repetition_rate x exposure
  double pulses() const { return count > 0 ? count : repetition_rate * exposure; }
};

struct AfterpulsingConfig {
  double probability = 0.0;  // afterpulses per detection
  double delay_mean = 0.3;   // metres of path: exponential delay after the dead time ends
};

struct SensorConfig {
  SensorModelKind model = SensorModelKind::Ideal;
  TemporalResponseConfig temporal_response;
  PhotonsConfig photons;
  PulsesConfig pulses;
  double ambient = 0.0;          // expected background counts per bin and pair (ambient + dark)
  double dark_count_rate = 0.0;  // Hz, added to `ambient` over the pulses' bins
  // Metres of path. 0: an ideal counter (Poisson counts, no pile-up). > 0: per-pulse detection,
  // blind for this long after each detection (>= the window: first photon per pulse only).
  double dead_time = 0.0;
  AfterpulsingConfig afterpulsing;
  std::uint64_t seed = 0;
  bool spad() const { return model == SensorModelKind::Spad; }
};

const char* to_string(SensorModelKind kind);
const char* to_string(ResponseShape shape);

// Parses the `sensor` section (absent: the ideal sensor). ConfigError with the location of the
// offending key on any problem.
SensorConfig parse_sensor_config(const ConfigNode& node);

// The resolved section as a YAML map (every key that applies, defaults filled in): written into
// the resolved config and, for spad sensors, into scene_info under `sensor`. Parsing it back
// gives the same SensorConfig.
void write_sensor_config(YamlWriter& w, const SensorConfig& sensor);
// The same keys into a map the caller has opened (scene_info adds `derived` to them).
void write_sensor_config_keys(YamlWriter& w, const SensorConfig& sensor);

}  // namespace ellipsis
