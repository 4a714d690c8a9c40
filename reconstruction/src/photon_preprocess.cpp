// Photon-count preprocessing (preprocess.h step 0): the Coates pile-up correction and the
// background subtraction from the pre-signal bins.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ellipsis/core/error.h"
#include "ellipsis/recon/preprocess.h"

namespace ellipsis {

namespace {

constexpr int kMinBackgroundBins = 8;   // fewer pre-signal bins give no usable mean
constexpr double kOnsetFraction = 0.1;  // onset: the summed histogram rises 10% above its floor
constexpr int kSmoothBins = 8;          // box smoothing of the summed histogram for the onset
constexpr double kGuardFraction = 0.2;  // the window stops this share of its length early

}  // namespace

std::optional<RecordedSensor> recorded_sensor(const Capture& capture) {
  return stored_sensor(capture.scene_info);
}

void correct_pileup(Capture& capture, double pulses) {
  for (std::size_t p = 0; p < capture.pairs(); ++p) {
    float* h = capture.pair_histogram(p);
    double remaining = pulses;  // pulses not yet detected before bin j
    for (int j = 0; j < capture.bins; ++j) {
      const double c = std::max(0.0, double(h[j]));
      if (c > remaining + 1e-6)
        throw InputError(
            fmt::format("preprocess.pulses = {} is below the {} counts of histogram {} "
                        "(up to bin {}): pile-up correction impossible",
                        pulses, pulses - remaining + c, p, j));
      // Every remaining pulse detected in this bin: the estimate diverges; keep the largest
      // finite one (half a pulse left undetected).
      const double ratio = std::min(c / remaining, 1.0 - 0.5 / std::max(remaining, 1.0));
      h[j] = remaining > 0 ? float(-pulses * std::log1p(-ratio)) : 0.0f;
      remaining -= c;
    }
  }
}

double subtract_background(Capture& capture, double from, double to) {
  const int bins = capture.bins;
  const double dt = capture.delta_t;
  const int first = std::clamp(int(std::ceil((from - capture.t_start) / dt - 1e-9)), 0, bins);
  int last = 0;  // window [first, last)
  if (to > 0.0) {
    last = std::clamp(int(std::floor((to - capture.t_start) / dt + 1e-9)), 0, bins);
  } else {
    // The earliest first return: the pair-summed histogram, smoothed, rising kOnsetFraction of
    // the way from its floor (minimum before the peak) to its peak.
    std::vector<double> sum(std::size_t(bins), 0.0), smooth(std::size_t(bins), 0.0);
    for (std::size_t p = 0; p < capture.pairs(); ++p)
      for (int k = 0; k < bins; ++k) sum[std::size_t(k)] += capture.pair_histogram(p)[k];
    for (int k = first; k < bins; ++k) {
      double s = 0;
      int n = 0;
      for (int j = k; j < std::min(bins, k + kSmoothBins); ++j, ++n) s += sum[std::size_t(j)];
      smooth[std::size_t(k)] = s / std::max(n, 1);
    }
    int peak = first;
    for (int k = first; k < bins; ++k)
      if (smooth[std::size_t(k)] > smooth[std::size_t(peak)]) peak = k;
    double floor_level = smooth[std::size_t(peak)];
    for (int k = first; k <= peak && k < bins; ++k)
      floor_level = std::min(floor_level, smooth[std::size_t(k)]);
    const double level = floor_level + kOnsetFraction * (smooth[std::size_t(peak)] - floor_level);
    int onset = first;
    while (onset < peak && smooth[std::size_t(onset)] <= level) ++onset;
    last = first + int(std::floor((onset - first) * (1.0 - kGuardFraction)));
  }
  if (last - first < kMinBackgroundBins)
    throw InputError(fmt::format(
        "background subtraction: the pre-signal window [{}, {}) holds {} bins (at least {} are "
        "needed): set preprocess.background_window",
        capture.t_start + first * dt, capture.t_start + last * dt, std::max(0, last - first),
        kMinBackgroundBins));
  double total = 0.0;
  for (std::size_t p = 0; p < capture.pairs(); ++p) {
    float* h = capture.pair_histogram(p);
    double s = 0.0;
    for (int k = first; k < last; ++k) s += h[k];
    const double b = s / double(last - first);
    for (int k = 0; k < bins; ++k) h[k] = float(h[k] - b);
    total += b;
  }
  return capture.pairs() ? total / double(capture.pairs()) : 0.0;
}

}  // namespace ellipsis
