// The sensor model: what a SPAD makes of the radiometric bins (docs/sensor.md). Applied to the
// capture after the film is normalised, pair by pair (Capture::pairs(), pair_histogram), in this
// order:
//   1. temporal response: the exact bin-integral convolution (temporal_response.h);
//   2. photons: scale to expected detected signal photons (photons.peak | per_point | laser);
//   3. background: + ambient + dark_count_rate x pulses x bin duration, uniform in time;
//   4. counting: dead time / pile-up and afterpulsing per laser pulse, or an ideal counter, with
//      Poisson / binomial statistics (photon_detection.h): integer counts.
// The expected counts (step 4's mean) go to OUT.mean.h5 beside the capture. Each pair draws from
// its own stream Pcg32(sensor.seed, pair), so the counts depend on the seed only, never on the
// thread count.
#pragma once

#include <filesystem>
#include <string>

#include "ellipsis/core/sensor_config.h"
#include "ellipsis/io/capture.h"
#include "ellipsis/render/photon_detection.h"
#include "ellipsis/render/temporal_response.h"

namespace ellipsis {

// What the model derived from its config for one capture (recorded in scene_info).
struct SensorSummary {
  double photon_scale_min = 0.0;  // expected photons per unit radiometric bin value (per pair:
  double photon_scale_max = 0.0;  //   min and max; equal unless photons come from the laser)
  double background_per_bin = 0.0;
  double pulses = 0.0;
  int dead_bins = 0;
  double response_mean = 0.0;         // metres of path
  double expected_signal_peak = 0.0;  // brightest expected signal bin (counts)
  double expected_total = 0.0;        // all expected counts of the capture
  double measured_total = 0.0;        // all measured counts
};

class SensorModel {
 public:
  // Reads a measured response file if configured (InputError naming it on problems).
  SensorModel(const SensorConfig& config, double bin_width);

  const SensorConfig& config() const { return m_config; }
  const BinKernel& kernel() const { return m_kernel; }
  const DetectionModel& detection() const { return m_detection; }

  // Turns `capture`'s radiometric H into counts, in place, and returns the capture of expected
  // counts (same geometry and scene_info). Parallel over pairs. RuntimeError if an expected
  // count exceeds what float32 holds as an exact integer (lower photons.* then).
  Capture apply(Capture& capture, SensorSummary* summary = nullptr) const;

  // The per-pair photon scales (step 2) for this capture's convolved signal.
  std::vector<double> photon_scales(const Capture& capture,
                                    const std::vector<double>& convolved) const;

 private:
  SensorConfig m_config;
  double m_bin_width;
  TemporalResponse m_response;
  BinKernel m_kernel;
  DetectionModel m_detection;
  double m_background = 0.0;
};

// scene_info's `sensor` entry: the resolved section plus the derived values.
void write_sensor_summary(YamlWriter& w, const SensorConfig& config,
                          const SensorSummary& summary);

// OUT.h5 -> OUT.mean.h5 (the expected counts beside a spad capture).
std::filesystem::path sensor_mean_path(const std::filesystem::path& capture_path);

// Speed of light used to turn path length into seconds (m/s).
inline constexpr double kSpeedOfLight = 299792458.0;
// Planck constant (J s), for photons per pulse from the pulse energy.
inline constexpr double kPlanck = 6.62607015e-34;

}  // namespace ellipsis
