// Statistics of rendered transients shared by the render tests: a config from text, the mean and
// standard error per bin of one pair over independent seeds, agreement with a reference (per
// bin z-scores and relative L2 error) and of two estimators with each other.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "ellipsis/render/renderer.h"

namespace ellipsis::test {

inline RenderConfig parse(const std::string& text, const std::filesystem::path& base = {}) {
  auto doc = ConfigDocument::load_string(text, "test.yaml");
  if (!base.empty()) doc->set_base_dir(base);
  return parse_render_config(ConfigNode::root(doc));
}

struct BinStats {
  std::vector<double> mean, se;
};

// Mean and standard error per bin of pair `point` over `seeds` independent renders, with the
// sample counts of replicate_pairs (below) and for the same reason; with vary_samples false all
// at c's own count (for a test of one sample count's own path).
inline BinStats replicate(RenderConfig c, int seeds, int point = 0, bool vary_samples = true) {
  const int bins = c.time.bins;
  std::vector<double> s1(bins, 0), s2(bins, 0);
  const long long samples = c.render.samples;
  for (int r = 0; r < seeds; ++r) {
    c.render.seed = 1000 + r;
    c.render.samples = samples + (vary_samples ? r % 4 : 0);
    const RenderResult res = render(c, {});
    const float* h = res.capture.H.data() + std::size_t(point) * bins;
    for (int k = 0; k < bins; ++k) {
      EXPECT_TRUE(std::isfinite(h[k]));
      s1[k] += h[k];
      s2[k] += double(h[k]) * h[k];
    }
  }
  BinStats out{std::vector<double>(bins), std::vector<double>(bins)};
  for (int k = 0; k < bins; ++k) {
    out.mean[k] = s1[k] / seeds;
    const double var =
        std::max(0.0, (s2[k] / seeds - out.mean[k] * out.mean[k]) * seeds / (seeds - 1));
    out.se[k] = std::sqrt(var / seeds);
  }
  return out;
}

// The same for every pair of the capture at once (one render per seed). Seed r renders
// samples + r % 4 samples: the stratification of the ellipsoidal estimator is the same for
// every seed at one sample count, so a stratum that straddles the boundary between two
// candidates (n p_j nearly an integer) picks the rarer one in a small fraction of all renders,
// and a few dozen seeds at one count can all miss it and show an se far below the estimator's
// spread (measured: +1.1 % at z = 55 in one bin at 32 samples, +0.8 % at z = 1.4 at 33). Each
// count is unbiased, so the mean over them is too, and their spread includes that of the
// stratification.
inline std::vector<BinStats> replicate_pairs(RenderConfig c, int seeds, int threads = 0) {
  const int bins = c.time.bins;
  std::vector<double> s1, s2;
  std::size_t pairs = 0;
  const long long samples = c.render.samples;
  for (int r = 0; r < seeds; ++r) {
    c.render.seed = 1000 + r;
    c.render.samples = samples + r % 4;
    const RenderResult res = render(c, {threads, false});
    if (r == 0) {
      pairs = res.capture.pairs();
      s1.assign(res.capture.H.size(), 0.0);
      s2.assign(res.capture.H.size(), 0.0);
    }
    for (std::size_t i = 0; i < res.capture.H.size(); ++i) {
      const double v = res.capture.H[i];
      EXPECT_TRUE(std::isfinite(v));
      s1[i] += v;
      s2[i] += v * v;
    }
  }
  std::vector<BinStats> out(pairs, BinStats{std::vector<double>(bins), std::vector<double>(bins)});
  for (std::size_t p = 0; p < pairs; ++p)
    for (int k = 0; k < bins; ++k) {
      const std::size_t i = p * bins + k;
      const double m = s1[i] / seeds;
      out[p].mean[k] = m;
      out[p].se[k] =
          std::sqrt(std::max(0.0, (s2[i] / seeds - m * m) * seeds / (seeds - 1)) / seeds);
    }
  return out;
}

// Per-bin z-scores (with a relative floor for the reference's own quadrature error and the
// float32 storage of H) and the relative L2 error; returns the relative L2 error.
inline double compare(const BinStats& got, const std::vector<double>& ref, const std::string& what,
                      double zmax = 5.0) {
  double e2 = 0, r2 = 0, peak = 0;
  for (double v : ref) peak = std::max(peak, v);
  for (std::size_t k = 0; k < ref.size(); ++k) {
    // Floors: the reference's own quadrature error (tail bins that only touch a vertex are
    // resolved by few angle steps), float32 storage, and 5e-4 of the value for a spread the
    // sample standard error misses: when n p_j is nearly an integer, one stratum straddles the
    // boundary between two candidates and picks the rarer one in a fraction of a percent of
    // the renders, so a few dozen seeds can all miss the event and show an se far below the
    // estimator's (measured: a bin at z = -22 with se 1e-5 of the value whose true spread is
    // 2.5e-3 per render).
    const double tol = zmax * got.se[k] + 5e-4 * ref[k] + 1e-6 * peak;
    EXPECT_LE(std::abs(got.mean[k] - ref[k]), tol)
        << what << " bin " << k << ": got " << got.mean[k] << " ref " << ref[k] << " se "
        << got.se[k];
    e2 += (got.mean[k] - ref[k]) * (got.mean[k] - ref[k]);
    r2 += ref[k] * ref[k];
  }
  EXPECT_GT(r2, 0) << what;
  return std::sqrt(e2 / r2);
}

// Two independent estimators of the same bins agree: |z| < 5 per bin (bins where both have
// zero spread must be equal) and a mean z^2 below 3 over the bins with spread.
// floor joins the standard errors as one more term, at least kRarePeakShare of the larger peak:
// for bins one estimator reaches only through rare picks, which all its seeds can miss (zero
// spread, zero mean; measured: 8e-10 against 0 at 2.4e-7 of the peak, a bunny's tail bin whose
// few visible faces the path tracer and the two-level choice rarely pick).
inline constexpr double kRarePeakShare = 1e-6;
inline void expect_same_mean(const BinStats& a, const BinStats& b, const std::string& what,
                             double floor = 0.0) {
  double chi2 = 0;
  int n = 0;
  double peak = 0;
  for (std::size_t k = 0; k < a.mean.size(); ++k)
    peak = std::max({peak, std::abs(a.mean[k]), std::abs(b.mean[k])});
  floor = std::max(floor, kRarePeakShare * peak);
  for (std::size_t k = 0; k < a.mean.size(); ++k) {
    const double spread2 = a.se[k] * a.se[k] + b.se[k] * b.se[k];
    const double se = std::sqrt(spread2 + floor * floor);
    if (!(spread2 > 0) && (a.mean[k] == b.mean[k] || !(se > 0))) {
      EXPECT_EQ(a.mean[k], b.mean[k]) << what << " bin " << k;  // no spread: exactly equal
      continue;
    }
    const double z = (a.mean[k] - b.mean[k]) / se;
    EXPECT_LT(std::abs(z), 5.0) << what << " bin " << k << ": " << a.mean[k] << " vs " << b.mean[k];
    if (!(spread2 > 0)) continue;  // the mean z^2 is over the bins with spread
    chi2 += z * z;
    ++n;
  }
  ASSERT_GT(n, 10) << what;
  EXPECT_LT(chi2 / n, 3.0) << what;
}

}  // namespace ellipsis::test
