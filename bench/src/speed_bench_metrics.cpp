// Error of a render against the reference, and the summaries of a ladder (time to an error
// target, error at a given time, power-law fit). Sums run in double over every (point, bin).
// Interpolation is linear in log-log: Monte Carlo errors fall as a power of time (e ~ t^-1/2
// for an unbiased estimator), which is a straight line there.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ellipsis/core/error.h"
#include "ellipsis/bench/speed_bench.h"

namespace ellipsis {

namespace {
// The quantile of the per-bin relative errors reported beside the maximum (p999_bin).
constexpr double kFireflyQuantile = 0.999;
}  // namespace

ErrorMetrics compare_to_reference(const std::vector<float>& h, const std::vector<float>& ref,
                                  double peak_fraction) {
  if (h.size() != ref.size())
    throw RuntimeError(
        fmt::format("bench: a render has {} values, the reference {}", h.size(), ref.size()));
  double e2 = 0, r2 = 0, sum_h = 0, sum_r = 0, peak = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double d = double(h[i]) - double(ref[i]);
    e2 += d * d;
    r2 += double(ref[i]) * ref[i];
    sum_h += h[i];
    sum_r += ref[i];
    peak = std::max(peak, double(ref[i]));
  }
  if (!(r2 > 0) || !(peak > 0)) throw RuntimeError("bench: the reference transient is all zeros");
  ErrorMetrics m;
  m.rel_l2 = std::sqrt(e2 / r2);
  m.rel_sum = std::abs(sum_h - sum_r) / std::abs(sum_r);
  const double threshold = peak_fraction * peak;
  std::vector<double> rel;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (!(double(ref[i]) >= threshold)) continue;
    rel.push_back(std::abs(double(h[i]) - double(ref[i])) / double(ref[i]));
    m.max_bin = std::max(m.max_bin, rel.back());
  }
  m.bins_judged = rel.size();
  m.p999_bin = nearest_rank_quantile(rel, kFireflyQuantile);
  return m;
}

double nearest_rank_quantile(std::vector<double>& values, double q) {
  if (values.empty()) return 0.0;
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * double(values.size()));
  const std::size_t i = std::size_t(std::max(rank, 1.0)) - 1;
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(i), values.end());
  return values[i];
}

double half_difference_error(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) throw RuntimeError("bench: reference halves differ in size");
  double d2 = 0, m2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = double(a[i]) - double(b[i]), m = 0.5 * (double(a[i]) + double(b[i]));
    d2 += d * d;
    m2 += m * m;
  }
  if (!(m2 > 0)) throw RuntimeError("bench: the reference transient is all zeros");
  return 0.5 * std::sqrt(d2 / m2);
}

namespace {

struct Point {
  double log_t, log_e;
};

// A method's runs with positive time and error, sorted by time.
std::vector<Point> curve(const std::vector<BenchRun>& runs, const std::string& method) {
  std::vector<Point> pts;
  for (const auto& r : runs)
    if (r.method == method && r.seconds > 0 && r.rel_l2 > 0)
      pts.push_back({std::log(r.seconds), std::log(r.rel_l2)});
  std::sort(pts.begin(), pts.end(),
            [](const Point& a, const Point& b) { return a.log_t < b.log_t; });
  return pts;
}

}  // namespace

std::optional<double> time_to_error(const std::vector<BenchRun>& runs, const std::string& method,
                                    double target) {
  const std::vector<Point> pts = curve(runs, method);
  if (pts.empty() || !(target > 0)) return std::nullopt;
  const double lt = std::log(target);
  if (pts.front().log_e <= lt) return std::exp(pts.front().log_t);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Point& a = pts[i - 1];
    const Point& b = pts[i];
    if (a.log_e > lt && b.log_e <= lt) {
      const double u = (a.log_e - lt) / (a.log_e - b.log_e);  // in (0, 1]
      return std::exp(a.log_t + u * (b.log_t - a.log_t));
    }
  }
  return std::nullopt;
}

std::optional<double> error_at_time(const std::vector<BenchRun>& runs, const std::string& method,
                                    double seconds) {
  const std::vector<Point> pts = curve(runs, method);
  if (pts.empty() || !(seconds > 0)) return std::nullopt;
  const double lt = std::log(seconds);
  if (pts.size() == 1)
    return std::abs(lt - pts[0].log_t) < 1e-12 ? std::optional<double>(std::exp(pts[0].log_e))
                                               : std::nullopt;
  if (lt < pts.front().log_t || lt > pts.back().log_t) return std::nullopt;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Point& a = pts[i - 1];
    const Point& b = pts[i];
    if (lt <= b.log_t) {
      const double span = b.log_t - a.log_t;
      const double u = span > 0 ? (lt - a.log_t) / span : 0.0;
      return std::exp(a.log_e + u * (b.log_e - a.log_e));
    }
  }
  return std::exp(pts.back().log_e);
}

std::pair<double, double> power_law_fit(const std::vector<BenchRun>& runs, const std::string& method) {
  const std::vector<Point> pts = curve(runs, method);
  if (pts.empty()) return {0.0, 0.0};
  double mx = 0, my = 0;
  for (const auto& p : pts) {
    mx += p.log_t;
    my += p.log_e;
  }
  mx /= double(pts.size());
  my /= double(pts.size());
  double sxx = 0, sxy = 0;
  for (const auto& p : pts) {
    sxx += (p.log_t - mx) * (p.log_t - mx);
    sxy += (p.log_t - mx) * (p.log_e - my);
  }
  const double b = sxx > 0 ? sxy / sxx : 0.0;
  return {my - b * mx, b};
}

}  // namespace ellipsis
