#include "ellipsis/render/sensor_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ellipsis/core/error.h"
#include "ellipsis/core/parallel.h"
#include "ellipsis/core/rng.h"

namespace ellipsis {

namespace {

// float32 holds every integer up to 2^24 exactly; a Poisson draw stays below it with
// overwhelming probability (over 40 standard deviations) when its mean is at most this.
constexpr double kMaxExpectedCount = 1.6e7;

}  // namespace

SensorModel::SensorModel(const SensorConfig& config, double bin_width)
    : m_config(config),
      m_bin_width(bin_width),
      m_response(TemporalResponse::from_config(config.temporal_response)),
      m_kernel(m_response.bin_kernel(bin_width)) {
  const double pulses = config.pulses.pulses();
  if (config.dead_time > 0) {
    m_detection.pulses = std::round(pulses);
    // Dead time to whole bins (at least one: a detection blinds the rest of its bin).
    m_detection.dead_bins = int(std::clamp(std::round(config.dead_time / bin_width), 1.0, 1e9));
    m_detection.afterpulse_probability = config.afterpulsing.probability;
    m_detection.afterpulse_delay_bins = config.afterpulsing.delay_mean / bin_width;
  }
  m_background = config.ambient + config.dark_count_rate * pulses * bin_width / kSpeedOfLight;
}

std::vector<double> SensorModel::photon_scales(const Capture& capture,
                                               const std::vector<double>& convolved) const {
  const PhotonsConfig& ph = m_config.photons;
  const std::size_t pairs = capture.pairs();
  const auto bins = std::size_t(capture.bins);
  std::vector<double> scales(pairs, 0.0);
  if (ph.kind == PhotonScaleKind::Laser) {
    // Photons per pulse x pulses x efficiency x (A_spot cos_out) x (A_aperture / d^2): the
    // Lambertian wall spot's radiance (H carries rho_w / pi) collected by the aperture.
    const double photons = ph.pulse_energy * ph.wavelength / (kPlanck * kSpeedOfLight) *
                           m_config.pulses.pulses() * ph.efficiency;
    for (std::size_t p = 0; p < pairs; ++p) {
      const Vec3& s = capture.grid_xyz[capture.sensor_of_pair(p)];
      const Vec3& n = capture.grid_normals[capture.sensor_of_pair(p)];
      const Vec3 to_sensor = capture.sensor_xyz - s;
      const double d2 = to_sensor.squaredNorm();
      if (!(d2 > 0.0))
        throw InputError(
            "sensor.photons.pulse_energy needs the sensor device away from the wall "
            "(capture.sensor_position)");
      const double cos_out = std::max(0.0, n.dot(to_sensor) / std::sqrt(d2));
      scales[p] = photons * ph.spot_area * cos_out * ph.aperture_area / d2;
    }
    return scales;
  }
  double peak = 0.0, total = 0.0;
  for (std::size_t i = 0; i < pairs * bins; ++i) {
    peak = std::max(peak, convolved[i]);
    total += convolved[i];
  }
  double scale = 0.0;
  if (ph.kind == PhotonScaleKind::Peak && peak > 0.0) scale = ph.peak / peak;
  if (ph.kind == PhotonScaleKind::PerPoint && total > 0.0)
    scale = ph.per_point * double(pairs) / total;
  std::fill(scales.begin(), scales.end(), scale);
  return scales;
}

Capture SensorModel::apply(Capture& capture, SensorSummary* summary) const {
  const std::size_t pairs = capture.pairs();
  const int bins = capture.bins;
  const auto nb = std::size_t(bins);
  // 1. Temporal response, in double, kept for the scale (one double per bin of the capture).
  std::vector<double> convolved(pairs * nb);
  parallel_for(
      pairs,
      [&](std::size_t p) {
        std::vector<double> in(capture.pair_histogram(p), capture.pair_histogram(p) + bins);
        m_kernel.apply(in.data(), convolved.data() + p * nb, bins);
      },
      16);
  // 2.-4.
  const std::vector<double> scales = photon_scales(capture, convolved);
  Capture mean = capture;
  double worst = 0.0;
  for (std::size_t p = 0; p < pairs; ++p)
    worst = std::max(
        worst, scales[p] * *std::max_element(convolved.begin() + std::ptrdiff_t(p * nb),
                                             convolved.begin() + std::ptrdiff_t((p + 1) * nb)));
  if (worst + m_background > kMaxExpectedCount)
    throw InputError(fmt::format(
        "the sensor expects {:.3g} counts in a bin, more than float32 capture files hold as exact "
        "integers ({:.3g}): lower sensor.photons (or sensor.ambient)",
        worst + m_background, kMaxExpectedCount));
  parallel_for(
      pairs,
      [&](std::size_t p) {
        std::vector<double> incident(nb), expected(nb), counts(nb);
        for (std::size_t k = 0; k < nb; ++k)
          incident[k] = scales[p] * convolved[p * nb + k] + m_background;
        expected_counts(incident.data(), bins, m_detection, expected.data());
        Pcg32 rng(m_config.seed, p);
        sample_counts(incident.data(), bins, m_detection, rng, counts.data());
        float* h = capture.pair_histogram(p);
        float* m = mean.pair_histogram(p);
        for (std::size_t k = 0; k < nb; ++k) {
          h[k] = float(counts[k]);
          m[k] = float(expected[k]);
        }
      },
      16);
  if (summary) {
    const auto [lo, hi] = std::minmax_element(scales.begin(), scales.end());
    summary->photon_scale_min = scales.empty() ? 0.0 : *lo;
    summary->photon_scale_max = scales.empty() ? 0.0 : *hi;
    summary->background_per_bin = m_background;
    summary->pulses = m_config.pulses.pulses();
    summary->dead_bins = m_detection.dead_bins;
    summary->response_mean = m_response.mean();
    summary->expected_signal_peak = worst;
    summary->expected_total = 0.0;
    summary->measured_total = 0.0;
    for (float v : mean.H) summary->expected_total += v;
    for (float v : capture.H) summary->measured_total += v;
  }
  return mean;
}

void write_sensor_summary(YamlWriter& w, const SensorConfig& config, const SensorSummary& s) {
  w.begin_map();
  write_sensor_config_keys(w, config);
  // The derived values carry every digit (the pulse count feeds the pile-up correction).
  const int digits = w.digits();
  w.precision(kExactDigits);
  w.key("derived").begin_map();
  w.key("photon_scale").begin_seq().value(s.photon_scale_min).value(s.photon_scale_max).end_seq();
  w.key("background_per_bin").value(s.background_per_bin);
  w.key("pulses").value(s.pulses);
  w.key("dead_time_bins").value(s.dead_bins);
  w.key("response_mean").value(s.response_mean);
  w.key("expected_signal_peak").value(s.expected_signal_peak);
  w.key("expected_total").value(s.expected_total);
  w.key("measured_total").value(s.measured_total);
  w.end_map().end_map();
  w.precision(digits);
}

std::filesystem::path sensor_mean_path(const std::filesystem::path& capture_path) {
  std::filesystem::path p = capture_path;
  return p.replace_extension(".mean" + capture_path.extension().string());
}

}  // namespace ellipsis
