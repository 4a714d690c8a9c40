// Preprocessing of a capture before reconstruction (docs/reconstruction.md, "Preprocessing"; any
// mode: every step acts on each (laser, sensor) pair's histogram, docs/non-confocal.md). Applied
// in this order, each step optional:
//   0. photon counts (SPAD captures, photon_preprocess.cpp): pile-up correction (Coates 1968)
//      on the raw histograms, then background subtraction from the pre-signal bins;
//   1. device legs: subtract |laser_xyz - l| + |s - sensor_xyz| from every histogram's times
//      (Zaragoza/tal captures include them), so that times become wall-to-wall path lengths;
//   2. direct return: zero the first N bins and/or every bin that starts below a path length
//      (the Stanford captures hold the wall's own reflection in bins up to ~600);
//   3. bin summing: add groups of K bins into one K times wider (4 ps -> 16 ps in the LCT demo);
//   4. cropping: keep bins in a path-length window and at most M bins; keep a sub-rectangle of
//      the scan grid.
// Defaults depend on the input format (default_preprocess_options) and never crop the time
// axis: the kept window is the capture's whole axis unless t_min, t_max or max_bins say
// otherwise (a fixed bin count would cut captures longer than the one it was chosen for). What a
// window cuts is reported (TimeWindowReport) so that the command's summary line can say it.
// All steps keep the convention that bin k holds the integral over
// [t_start + k dt, t_start + (k+1) dt).
#pragma once

#include <array>
#include <optional>
#include <string>

#include "ellipsis/core/config_node.h"
#include "ellipsis/io/capture.h"
#include "ellipsis/io/scene_info.h"

namespace ellipsis {

enum class DeviceLegs { Auto, Remove, Keep };  // Auto: remove when the capture's times hold them
// Auto: on when the capture's scene_info records a SPAD sensor (sensor.model: spad) that needs it
// (pile-up: a dead time, i.e. per-pulse detection; background: any spad sensor); off otherwise
// (our ideal renders, Stanford and Zaragoza captures, whose pulses are not recorded).
enum class PhotonStep { Auto, On, Off };

struct PreprocessOptions {
  DeviceLegs device_legs = DeviceLegs::Auto;
  int direct_bins = 0;       // zero bins [0, direct_bins) of the input (before summing)
  double direct_path = 0.0;  // zero bins whose start lies below this path length (metres)
  int bin_sum = 1;           // K >= 1 bins summed into one
  double t_min = 0.0;        // crop: keep bins inside [t_min, t_max] (path metres); t_max = 0
  double t_max = 0.0;        //   means no upper limit
  int max_bins = 0;          // crop: keep at most this many bins (0 = all)
  std::array<int, 4> scan_crop{0, 0, 0, 0};  // [ix0, iy0, nx, ny]; nx = 0 or ny = 0: whole grid
  PhotonStep pileup = PhotonStep::Auto;      // Coates correction of first-photon pile-up
  double pulses = 0.0;  // laser pulses per histogram for it; 0: from scene_info (sensor.pulses)
  PhotonStep background = PhotonStep::Auto;  // subtract the mean of the pre-signal bins
  // Pre-signal window (path metres, [from, to)); to = 0: automatic (photon_preprocess.cpp).
  std::array<double, 2> background_window{0.0, 0.0};
};

// Defaults by Capture::source_format: "stanford" -> direct_bins 600, bin_sum 4 (the LCT demo's
// pipeline, without its crop to 512 bins: that keeps the whole axis of the 2048-bin captures it
// was written for and half of a 4096-bin one); "ellipsis", "zaragoza" and anything else ->
// nothing but Auto legs.
PreprocessOptions default_preprocess_options(const std::string& source_format);

// Reads the `preprocess` section (keys: device_legs auto|remove|keep, direct_bins, direct_path,
// bin_sum, t_min, t_max, max_bins, scan_crop, pileup auto|on|off, pulses, background
// auto|on|off, background_window), keeping `opts`' values for absent keys.
void parse_preprocess_options(const ConfigNode& node, PreprocessOptions& opts);

// What the time window (bin summing and cropping) dropped, in path length and in the capture's
// own bins (after the device legs are removed, before summing).
struct TimeWindowReport {
  double capture_t0 = 0.0, capture_t1 = 0.0;  // path covered by the capture's bins, metres
  double kept_t0 = 0.0, kept_t1 = 0.0;        // path covered by the kept bins
  int capture_bins = 0;
  int dropped_bins = 0;          // capture bins not entirely inside the kept window
  double dropped_signal = 0.0;   // their share of the signal left after the direct return
  bool cuts() const { return dropped_bins > 0; }
};

// "" when nothing is dropped, else a clause for a summary line naming the window, the dropped
// bins, their share of the signal and the keys that set the window.
std::string time_window_note(const TimeWindowReport& report);

// The whole pipeline above (non-finite samples are first set to 0). Throws InputError when the
// options leave no bins or no scan points. Fills `report` when given.
Capture preprocess(const Capture& capture, const PreprocessOptions& opts,
                   TimeWindowReport* report = nullptr);

// The steps, exposed for tests and other pipelines.
// Subtracts every pair's device legs |laser_xyz - l| + |s - sensor_xyz| from its times: the
// shortest legs from t_start, the rest by shifting each histogram earlier with exact re-binning of
// the piecewise-constant signal (a shift by (m + f) bins splits each bin between two); clears the
// flag.
void remove_device_legs(Capture& capture);
void remove_direct_return(Capture& capture, int first_bins, double below_path);
void sum_bins(Capture& capture, int factor);  // drops a last incomplete group
void crop_time(Capture& capture, double t_min, double t_max, int max_bins);
// Crops the sensor grid (and a confocal capture's laser grid with it; single and exhaustive
// captures keep every laser spot).
void crop_scan(Capture& capture, int ix0, int iy0, int nx, int ny);

// Photon-count steps (photon_preprocess.cpp).
// The SPAD parameters a capture's scene_info records (io/scene_info.h stored_sensor): whether it
// detected per pulse (dead_time > 0) and its pulses; nullopt without a spad sensor entry.
using RecordedSensor = StoredSensor;
std::optional<RecordedSensor> recorded_sensor(const Capture& capture);
// Coates (1968): the incident expected photons of bin j from first-photon counts c over N
// pulses, lambda_j = -N ln(1 - c_j / (N - sum_{i<j} c_i)). InputError if a histogram holds more
// counts than pulses.
void correct_pileup(Capture& capture, double pulses);
// Subtracts from every histogram the mean of its bins in [from, to) (path metres); to = 0: the
// automatic window from the first bin at or after `from` to a guard before the earliest first
// return of the pair-summed histogram (InputError when that leaves fewer than 8 bins).
// Returns the mean background subtracted per bin.
double subtract_background(Capture& capture, double from, double to);

}  // namespace ellipsis
