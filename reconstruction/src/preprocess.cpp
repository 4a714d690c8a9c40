#include "ellipsis/recon/preprocess.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "ellipsis/core/error.h"
#include "ellipsis/io/bin_shift.h"

namespace ellipsis {

PreprocessOptions default_preprocess_options(const std::string& source_format) {
  PreprocessOptions opts;
  if (source_format == "stanford") {
    // The LCT demo (cnlos_reconstruction.m): zero bins 1:600 of 4 ps (the wall's direct
    // reflection), sum pairs twice (4 -> 16 ps). Its crop to 512 bins is not a default: it keeps
    // the whole axis of a 2048-bin capture but cuts a 4096-bin one in half (the 32 x 32 x 4096
    // outdoor capture then ends 5 cm behind its object).
    opts.direct_bins = 600;
    opts.bin_sum = 4;
  }
  return opts;
}

void parse_preprocess_options(const ConfigNode& node, PreprocessOptions& opts) {
  const std::string legs_default = opts.device_legs == DeviceLegs::Auto     ? "auto"
                                   : opts.device_legs == DeviceLegs::Remove ? "remove"
                                                                            : "keep";
  const std::string legs = node.get_choice("device_legs", legs_default, {"auto", "remove", "keep"});
  opts.device_legs = legs == "auto"     ? DeviceLegs::Auto
                     : legs == "remove" ? DeviceLegs::Remove
                                        : DeviceLegs::Keep;
  opts.direct_bins = int(node.get_int("direct_bins", opts.direct_bins, 0, 1 << 30));
  opts.direct_path = node.get_double("direct_path", opts.direct_path, 0.0, 1e6);
  opts.bin_sum = int(node.get_int("bin_sum", opts.bin_sum, 1, 1 << 20));
  opts.t_min = node.get_double("t_min", opts.t_min, -1e6, 1e6);
  opts.t_max = node.get_double("t_max", opts.t_max, 0.0, 1e6);
  opts.max_bins = int(node.get_int("max_bins", opts.max_bins, 0, 1 << 30));
  const std::array<long long, 4> fallback{opts.scan_crop[0], opts.scan_crop[1], opts.scan_crop[2],
                                          opts.scan_crop[3]};
  const std::array<long long, 4> crop = node.get_ints<4>("scan_crop", fallback, 0, 1 << 20);
  for (int i = 0; i < 4; ++i) opts.scan_crop[i] = int(crop[i]);
  const auto step = [&](std::string_view key, PhotonStep current) {
    const std::string d = current == PhotonStep::Auto ? "auto" : current == PhotonStep::On ? "on" : "off";
    const std::string v = node.get_choice(key, d, {"auto", "on", "off"});
    return v == "auto" ? PhotonStep::Auto : v == "on" ? PhotonStep::On : PhotonStep::Off;
  };
  // pileup (auto): Coates correction; pulses (0 = from scene_info): pulses per histogram.
  opts.pileup = step("pileup", opts.pileup);
  opts.pulses = node.get_double("pulses", opts.pulses, 0.0, 1e15);
  // background (auto): pre-signal mean subtraction over background_window ([0, 0]: automatic).
  opts.background = step("background", opts.background);
  opts.background_window = node.get_doubles<2>("background_window", opts.background_window);
  node.reject_unread_keys();
}

void remove_device_legs(Capture& capture) {
  const int bins = capture.bins;
  // Every (laser spot l, sensor spot s) pair's legs |laser_xyz - l| + |s - sensor_xyz|
  // (confocal: l = s).
  const std::size_t points = capture.pairs();
  std::vector<double> legs(points);
  for (std::size_t p = 0; p < points; ++p) legs[p] = capture.device_legs(p);
  // The shortest legs go into t_start (exact, no re-binning); only the differences move bins,
  // so no histogram loses its early bins. Each moves earlier by its extra legs
  // (io/bin_shift.h: exact for a signal constant within bins).
  const double lmin = points ? *std::min_element(legs.begin(), legs.end()) : 0.0;
  capture.t_start -= lmin;
  std::vector<float> original(bins);
  for (std::size_t p = 0; p < points; ++p) {
    float* h = capture.H.data() + p * bins;
    std::copy(h, h + bins, original.begin());
    std::fill(h, h + bins, 0.0f);
    add_shifted(original.data(), bins, bin_shift(-(legs[p] - lmin) / capture.delta_t), h, bins);
  }
  capture.t_accounts_first_and_last_bounces = false;
}

void remove_direct_return(Capture& capture, int first_bins, double below_path) {
  int cut = std::min(first_bins, capture.bins);
  if (below_path > capture.t_start) {
    // Bins whose start t_start + k dt lies below the threshold.
    const double k = std::ceil((below_path - capture.t_start) / capture.delta_t - 1e-9);
    cut = std::max(cut, int(std::min<double>(k, capture.bins)));
  }
  if (cut <= 0) return;
  for (std::size_t p = 0; p < capture.pairs(); ++p)
    std::fill_n(capture.pair_histogram(p), cut, 0.0f);
}

void sum_bins(Capture& capture, int factor) {
  if (factor <= 1) return;
  const int out_bins = capture.bins / factor;
  if (out_bins < 1)
    throw InputError("preprocess.bin_sum = " + std::to_string(factor) + " exceeds the " +
                     std::to_string(capture.bins) + " bins of the capture");
  std::vector<float> out(capture.pairs() * out_bins, 0.0f);
  for (std::size_t p = 0; p < capture.pairs(); ++p) {
    const float* h = capture.pair_histogram(p);
    float* o = out.data() + p * out_bins;
    for (int k = 0; k < out_bins; ++k) {
      double s = 0.0;
      for (int j = 0; j < factor; ++j) s += h[k * factor + j];
      o[k] = float(s);
    }
  }
  capture.H = std::move(out);
  capture.bins = out_bins;
  capture.delta_t *= factor;
}

void crop_time(Capture& capture, double t_min, double t_max, int max_bins) {
  const double dt = capture.delta_t;
  int first = 0, last = capture.bins;  // [first, last)
  if (t_min > capture.t_start)
    first = int(std::min<double>(std::ceil((t_min - capture.t_start) / dt - 1e-9), capture.bins));
  if (t_max > 0.0)
    last = int(
        std::clamp<double>(std::floor((t_max - capture.t_start) / dt + 1e-9), 0.0, capture.bins));
  if (max_bins > 0) last = std::min(last, first + max_bins);
  if (last <= first)
    throw InputError("preprocessing leaves no time bins (t_min " + std::to_string(t_min) +
                     ", t_max " + std::to_string(t_max) + ", capture covers [" +
                     std::to_string(capture.t_start) + ", " +
                     std::to_string(capture.t_start + capture.bins * dt) + "] m)");
  if (first == 0 && last == capture.bins) return;
  const int out_bins = last - first;
  std::vector<float> out(capture.pairs() * out_bins);
  for (std::size_t p = 0; p < capture.pairs(); ++p)
    std::copy_n(capture.pair_histogram(p) + first, out_bins, out.data() + p * out_bins);
  capture.H = std::move(out);
  capture.bins = out_bins;
  capture.t_start += first * dt;
}

void crop_scan(Capture& capture, int ix0, int iy0, int nx, int ny) {
  if (nx <= 0 || ny <= 0) return;
  if (ix0 < 0 || iy0 < 0 || ix0 + nx > capture.nx || iy0 + ny > capture.ny)
    throw InputError("preprocess.scan_crop [" + std::to_string(ix0) + ", " + std::to_string(iy0) +
                     ", " + std::to_string(nx) + ", " + std::to_string(ny) + "] does not fit the " +
                     std::to_string(capture.nx) + " x " + std::to_string(capture.ny) +
                     " scan grid");
  // The sensor grid is cropped; a confocal capture's laser grid with it (the same spots), a
  // single or exhaustive capture's laser spots are all kept.
  const bool confocal = capture.confocal();
  Capture out = capture;
  out.resize(capture.mode, confocal ? nx : capture.laser_nx, confocal ? ny : capture.laser_ny, nx,
             ny, capture.bins);
  const std::size_t lasers = confocal ? 1 : capture.laser_points();
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      const std::size_t src = capture.point_index(ix0 + ix, iy0 + iy);
      const std::size_t dst = out.point_index(ix, iy);
      out.grid_xyz[dst] = capture.grid_xyz[src];
      out.grid_normals[dst] = capture.grid_normals[src];
      for (std::size_t l = 0; l < lasers; ++l) {
        // Exhaustive pair index l * sensor_points + s; confocal and single: s (l = 0).
        std::copy_n(capture.pair_histogram(l * capture.sensor_points() + src), capture.bins,
                    out.pair_histogram(l * out.sensor_points() + dst));
      }
    }
  }
  if (confocal) {
    out.laser_grid_xyz = out.grid_xyz;  // the laser spots are the sensor spots
    out.laser_grid_normals = out.grid_normals;
  } else {
    out.laser_grid_xyz = capture.laser_grid_xyz;
    out.laser_grid_normals = capture.laser_grid_normals;
  }
  capture = std::move(out);
}

namespace {

// Signal per capture bin, summed over the scan points (|h|: noisy captures may hold negatives).
std::vector<double> signal_per_bin(const Capture& c) {
  std::vector<double> total(c.bins, 0.0);
  const std::size_t points = std::size_t(c.nx) * c.ny;
  for (std::size_t p = 0; p < points; ++p) {
    const float* h = c.H.data() + p * c.bins;
    for (int k = 0; k < c.bins; ++k) total[k] += std::abs(double(h[k]));
  }
  return total;
}

// Capture bins that do not lie wholly inside the kept window, and their share of the signal.
// `signal`: per bin of the capture whose bin k covers [t0 + k dt, t0 + (k + 1) dt).
TimeWindowReport window_report(double t0, double dt, const std::vector<double>& signal,
                               const Capture& after) {
  constexpr double kTolerance = 1e-6;  // bins (float32 times of the files)
  const int bins = int(signal.size());
  TimeWindowReport r;
  r.capture_bins = bins;
  r.capture_t0 = t0;
  r.capture_t1 = t0 + bins * dt;
  r.kept_t0 = after.t_start;
  r.kept_t1 = after.t_start + after.bins * after.delta_t;
  double total = 0.0, dropped = 0.0;
  for (int k = 0; k < bins; ++k) {
    const double a = (t0 + k * dt - r.kept_t0) / dt;
    const double b = (r.kept_t1 - t0 - (k + 1) * dt) / dt;
    total += signal[k];
    if (a < -kTolerance || b < -kTolerance) {
      ++r.dropped_bins;
      dropped += signal[k];
    }
  }
  r.dropped_signal = total > 0.0 ? dropped / total : 0.0;
  return r;
}

}  // namespace

std::string time_window_note(const TimeWindowReport& r) {
  if (!r.cuts()) return "";
  return fmt::format(
      "; the time window [{:.4g}, {:.4g}] m cuts the capture's [{:.4g}, {:.4g}] m: {} of {} bins "
      "dropped, holding {:.3g} % of the signal (preprocess.t_min, t_max, max_bins, bin_sum)",
      r.kept_t0, r.kept_t1, r.capture_t0, r.capture_t1, r.dropped_bins, r.capture_bins,
      100.0 * r.dropped_signal);
}

Capture preprocess(const Capture& input, const PreprocessOptions& opts, TimeWindowReport* report) {
  if (input.nx <= 0 || input.ny <= 0 || input.bins <= 0 || !(input.delta_t > 0.0))
    throw InputError("capture has no scan points, no bins or a non-positive bin width");
  if (input.H.size() != input.pairs() * std::size_t(input.bins) ||
      input.laser_grid_xyz.size() != input.laser_points() ||
      input.grid_xyz.size() != input.sensor_points())
    throw InputError(std::string("the ") + to_string(input.mode) +
                     " capture's arrays do not match its laser grid, sensor grid and bins");
  Capture c = input;
  // Outputs must never hold NaN/Inf: a non-finite sample (a broken measurement) counts as 0.
  for (float& h : c.H)
    if (!std::isfinite(h)) h = 0.0f;
  // Photon counts first: pile-up acts on the raw arrival histograms, direct return included.
  const std::optional<RecordedSensor> sensor = recorded_sensor(c);
  const bool pileup = opts.pileup == PhotonStep::On ||
                      (opts.pileup == PhotonStep::Auto && sensor && sensor->per_pulse);
  if (pileup) {
    const double pulses = opts.pulses > 0 ? opts.pulses : sensor ? sensor->pulses : 0.0;
    if (!(pulses >= 1))
      throw InputError("preprocess.pileup needs preprocess.pulses (the capture records no pulses)");
    correct_pileup(c, pulses);
  }
  if (opts.background == PhotonStep::On || (opts.background == PhotonStep::Auto && sensor))
    // The automatic window starts after the direct return that step 2 removes.
    subtract_background(c,
                        std::max({opts.background_window[0], opts.direct_path,
                                  c.t_start + opts.direct_bins * c.delta_t}),
                        opts.background_window[1]);
  crop_scan(c, opts.scan_crop[0], opts.scan_crop[1], opts.scan_crop[2], opts.scan_crop[3]);
  const bool legs = opts.device_legs == DeviceLegs::Remove ||
                    (opts.device_legs == DeviceLegs::Auto && c.t_accounts_first_and_last_bounces);
  if (legs) remove_device_legs(c);
  remove_direct_return(c, opts.direct_bins, opts.direct_path);
  const double t0 = c.t_start, dt = c.delta_t;
  const std::vector<double> signal = report ? signal_per_bin(c) : std::vector<double>{};
  sum_bins(c, opts.bin_sum);
  crop_time(c, opts.t_min, opts.t_max, opts.max_bins);
  if (report) *report = window_report(t0, dt, signal, c);
  return c;
}

}  // namespace ellipsis
