// The ellipsoidal connection's Russian roulette (EllipsoidalConnection::set_roulette;
// docs/rendering.md, "Roulette"): each triangle it draws for is kept with probability exactly
// importance / threshold (systematic sampling over a regular grid of draws: within one
// draw of that share), a share below every importance changes no sample, and the estimates keep
// their expectation: per bin, the mean over many builds' samples of inv_pdf is the exact area of
// the mesh inside the bin (area_below at the bin's ends), and agrees with the plain choice's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "ellipsis/geometry/ellipse_section.h"
#include "ellipsis/render/ellipsoidal_connection.h"

namespace ellipsis {
namespace {

// A 12 x 12 grid of quads (288 triangles, ~1.7 cm across) on a gently curved sheet about 1 m
// in front of the foci: small triangles (tents), each spanning a few 1 cm bins.
constexpr int kGrid = 12;
constexpr double kBinWidth = 0.01;

PathLengthBvh sheet() {
  std::vector<Vec3> v;
  for (int j = 0; j <= kGrid; ++j)
    for (int i = 0; i <= kGrid; ++i) {
      const double x = -0.1 + 0.2 * i / kGrid, y = -0.1 + 0.2 * j / kGrid;
      v.emplace_back(x, y, 1.0 + 0.3 * x + 0.5 * x * y + 0.2 * y * y);
    }
  std::vector<std::array<std::uint32_t, 3>> f;
  const auto at = [](int i, int j) { return std::uint32_t(j * (kGrid + 1) + i); };
  for (int j = 0; j < kGrid; ++j)
    for (int i = 0; i < kGrid; ++i) {
      f.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      f.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return PathLengthBvh::from_mesh(v, f);
}

// Importances spread over 400x (e^-6 .. 1) in no spatial order: most of them are below the
// mean, which a share of 1 makes the threshold.
double importance_of(std::uint32_t id) {
  const double frac = std::fmod(0.6180339887 * (id + 1), 1.0);
  return std::exp(-6.0 * frac);
}

struct Window {
  Vec3 f1, f2;
  double t0;
  int bins;
};

Window window_of(const PathLengthBvh& bvh, const Vec3& f1, const Vec3& f2) {
  const PathLengthRange r = path_length_bounds_fast(f1, f2, bvh.bounds());
  return {f1, f2, r.min, int(std::ceil((r.max - r.min) / kBinWidth))};
}

std::size_t set_up(EllipsoidalConnection& conn, const Window& w, double share, double u) {
  const std::size_t n = conn.query(w.f1, w.f2, w.t0, kBinWidth, 0, w.bins - 1);
  conn.set_roulette(share, u);
  for (std::size_t i = 0; i < n; ++i) conn.set_importance(i, importance_of(conn.triangle(i)));
  conn.build();
  return n;
}

// The exact area of the mesh whose path length lies in each bin.
std::vector<double> exact_areas(const PathLengthBvh& bvh, const Window& w) {
  const Foci foci(w.f1, w.f2);
  std::vector<double> area(std::size_t(w.bins), 0.0);
  for (std::uint32_t f = 0; f < bvh.size(); ++f) {
    const SectionSetup st = prepare_section(foci, bvh.triangle(f));
    for (int k = 0; k < w.bins; ++k) {
      const double lo = w.t0 + k * kBinWidth, hi = lo + kBinWidth;
      area[std::size_t(k)] += area_below(st, hi - 2.0 * st.h) - area_below(st, lo - 2.0 * st.h);
    }
  }
  return area;
}

TEST(ConnectionRoulette, KeepsEachTriangleWithItsProbability) {
  const PathLengthBvh bvh = sheet();
  const ConnectionMesh mesh(bvh);
  EllipsoidalConnection conn(mesh);
  const Window w = window_of(bvh, Vec3(-0.1, 0.0, 0.0), Vec3(0.1, 0.0, 0.0));
  const double share = 1.0;
  // The threshold: share x the mean importance of the window's triangles.
  std::size_t n = conn.query(w.f1, w.f2, w.t0, kBinWidth, 0, w.bins - 1);
  ASSERT_EQ(n, bvh.size());
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += importance_of(conn.triangle(i));
  const double threshold = share * total / double(n);
  constexpr int kDraws = 1000;
  std::vector<int> kept(n, 0);
  std::vector<bool> rouletted(n, false);
  for (int r = 0; r < kDraws; ++r) {
    ASSERT_EQ(set_up(conn, w, share, (r + 0.5) / kDraws), n);
    for (std::size_t i = 0; i < n; ++i) {
      const double imp = importance_of(conn.triangle(i)), now = conn.pick_importance(i);
      if (r == 0) rouletted[i] = now != imp;
      // Above the threshold: untouched in every draw; below it out, or in at the threshold's
      // weight.
      if (!rouletted[i]) {
        EXPECT_EQ(now, imp);
        continue;
      }
      ASSERT_LT(imp, threshold);
      EXPECT_TRUE(now == 0.0 || now == threshold) << now;
      kept[i] += now > 0.0;
    }
  }
  EXPECT_GT(std::count(rouletted.begin(), rouletted.end(), true), long(n) / 2);  // most of them
  for (std::size_t i = 0; i < n; ++i) {
    const double imp = importance_of(conn.triangle(i));
    if (!rouletted[i]) continue;
    // A regular grid of draws meets the keeping interval (length q mod 1) floor or ceil of
    // kDraws x q times.
    EXPECT_NEAR(kept[i], kDraws * imp / threshold, 1.0 + 1e-9) << "triangle " << i;
  }
}

TEST(ConnectionRoulette, AShareBelowEveryImportanceChangesNoSample) {
  const PathLengthBvh bvh = sheet();
  const ConnectionMesh mesh(bvh);
  EllipsoidalConnection plain(mesh), tiny(mesh);
  const Window w = window_of(bvh, Vec3(0.0, 0.0, 0.0), Vec3(0.0, 0.0, 0.0));
  set_up(plain, w, 0.0, 0.0);
  set_up(tiny, w, 1e-6, 0.7);  // e^-6 / mean(~0.17) ~ 0.015: far above 1e-6
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < w.bins; ++k) {
    EXPECT_EQ(plain.bin_weight(k), tiny.bin_weight(k));
    for (int s = 0; s < 20 && plain.bin_weight(k) > 0.0; ++s) {
      const double a = u(rng), b = u(rng);
      ConnectionSample x, y;
      ASSERT_EQ(plain.sample(k, a, b, &x), tiny.sample(k, a, b, &y));
      EXPECT_EQ(x.inv_pdf, y.inv_pdf);
      EXPECT_EQ(x.triangle, y.triangle);
    }
  }
}

// Mean and standard error per bin of inv_pdf over `builds` builds (each with its own roulette
// draw) of `per_bin` stratified samples each.
struct PerBin {
  std::vector<double> mean, se;
};
PerBin estimate(const PathLengthBvh& bvh, const Window& w, double share, int builds, int per_bin,
                std::uint64_t seed) {
  const ConnectionMesh mesh(bvh);
  EllipsoidalConnection conn(mesh);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> s1(std::size_t(w.bins), 0.0), s2(std::size_t(w.bins), 0.0);
  for (int b = 0; b < builds; ++b) {
    set_up(conn, w, share, u(rng));
    for (int k = 0; k < w.bins; ++k) {
      double sum = 0.0;
      for (int s = 0; s < per_bin && conn.bin_weight(k) > 0.0; ++s) {
        ConnectionSample smp;
        if (conn.sample(k, (s + u(rng)) / per_bin, u(rng), &smp)) sum += smp.inv_pdf;
      }
      const double x = sum / per_bin;
      s1[std::size_t(k)] += x;
      s2[std::size_t(k)] += x * x;
    }
  }
  PerBin out{std::vector<double>(std::size_t(w.bins)), std::vector<double>(std::size_t(w.bins))};
  for (std::size_t k = 0; k < out.mean.size(); ++k) {
    out.mean[k] = s1[k] / builds;
    const double var = std::max(0.0, s2[k] / builds - out.mean[k] * out.mean[k]);
    out.se[k] = std::sqrt(var / (builds - 1));
  }
  return out;
}

// Per bin z-scores against the exact areas (and the roulette's against the plain choice's): a
// roulette without its 1 / q weight falls 35-60 % short in the bins that hold area, z down to
// -227 against the areas and -18 against the plain choice (checked).
TEST(ConnectionRoulette, KeepsEveryBinsExpectation) {
  const PathLengthBvh bvh = sheet();
  for (const auto& [f1, f2] : {std::pair{Vec3(-0.1, 0.0, 0.0), Vec3(0.1, 0.0, 0.0)},
                               std::pair{Vec3(0.05, 0.02, 0.0), Vec3(0.05, 0.02, 0.0)}}) {
    const Window w = window_of(bvh, f1, f2);
    const std::vector<double> area = exact_areas(bvh, w);
    const PerBin roulette = estimate(bvh, w, 1.0, 3000, 2, 11);
    const PerBin plain = estimate(bvh, w, 0.0, 3000, 2, 12);
    int tested = 0;
    double sum_z2 = 0.0;
    for (int k = 0; k < w.bins; ++k) {
      const std::size_t b = std::size_t(k);
      if (!(area[b] > 1e-6)) continue;  // a bin the mesh only touches
      ++tested;
      ASSERT_GT(roulette.se[b], 0.0);
      const double z = (roulette.mean[b] - area[b]) / roulette.se[b];
      const double z_plain =
          (roulette.mean[b] - plain.mean[b]) / std::hypot(roulette.se[b], plain.se[b]);
      EXPECT_LT(std::abs(z), 5.0) << "bin " << k << ": " << roulette.mean[b] << " vs " << area[b];
      EXPECT_LT(std::abs(z_plain), 5.0) << "bin " << k;
      EXPECT_LT(std::abs(plain.mean[b] - area[b]) / plain.se[b], 5.0) << "plain, bin " << k;
      sum_z2 += z * z;
    }
    ASSERT_GE(tested, 5);
    // The z-scores' mean square: about 1 (its own spread ~sqrt(2 / tested)).
    EXPECT_LT(sum_z2 / tested, 1.0 + 6.0 * std::sqrt(2.0 / tested));
  }
}

}  // namespace
}  // namespace ellipsis
