// BulgeCdf (render/bulge_cdf.h), the first-order area share below a path length of a small
// triangle, against the exact share (area_below of the triangle's section setup) and against the
// tent of the linear interpolant it corrects: random triangles 2-4 cm across, 0.5-1 m from a
// sphere's centre or a spheroid's foci, tilted at random. The closed form's pieces are checked for
// their ends and their continuity at the middle vertex.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "ellipsis/geometry/ellipse_section.h"
#include "ellipsis/render/bulge_cdf.h"

namespace ellipsis {
namespace {

struct Worst {
  double bulge = 0, tent = 0;
  int trusted = 0;
};

// The interpolant's tent CDF (vertex values g0 <= g1 <= g2).
double tent_cdf(double t, double g0, double g1, double g2) {
  if (t <= g0) return 0.0;
  if (t >= g2) return 1.0;
  if (t < g1) return (t - g0) * (t - g0) / ((g2 - g0) * (g1 - g0));
  return 1.0 - (g2 - t) * (g2 - t) / ((g2 - g0) * (g2 - g1));
}

// Over 40 triangles and 64 path lengths across each one's range: the largest difference from
// the exact share, for the trusted triangles, of the bubble's CDF and of the tent's.
Worst worst_errors(const Vec3& f1, const Vec3& f2, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Foci foci(f1, f2);
  Worst w;
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 dir = Vec3(0.6 * (u(rng) - 0.5), 0.6 * (u(rng) - 0.5), 1.0).normalized();
    const Vec3 c = (0.5 + 0.5 * u(rng)) * dir;
    const Vec3 n = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    const Vec3 a = n.unitOrthogonal(), b = n.cross(a);
    const double size = 0.02 + 0.02 * u(rng);
    std::array<Vec3, 3> q;
    for (int k = 0; k < 3; ++k) {
      const double phi = 2.0 * std::numbers::pi / 3.0 * k + 0.5 * u(rng);
      q[std::size_t(k)] = c + 0.5 * size * (std::cos(phi) * a + std::sin(phi) * b);
    }
    std::sort(q.begin(), q.end(), [&](const Vec3& x, const Vec3& y) {
      return foci.path_length(x) < foci.path_length(y);
    });
    const double g0 = foci.path_length(q[0]), g1 = foci.path_length(q[1]),
                 g2 = foci.path_length(q[2]);
    // The midpoint deficits, exactly (not the connection's first-order estimate of them).
    const auto deficit = [&](int i, int j) {
      const Vec3& x = q[std::size_t(i)];
      const Vec3& y = q[std::size_t(j)];
      return 0.5 * (foci.path_length(x) + foci.path_length(y)) - foci.path_length(0.5 * (x + y));
    };
    const BulgeCdf cdf(g0, g1, g2, deficit(0, 1), deficit(1, 2), deficit(0, 2));
    EXPECT_EQ(cdf(g0), 0.0);
    EXPECT_NEAR(cdf(g2), 1.0, 1e-12);
    EXPECT_NEAR(cdf(std::nextafter(g1, 0.0)), cdf(g1), 1e-9) << "continuous at g1";
    if (!cdf.trusted) continue;
    ++w.trusted;
    const Triangle tri{q[0], q[1], q[2]};
    const SectionSetup st = prepare_section(foci, tri);
    for (int k = 1; k < 64; ++k) {
      const double t = g0 + (g2 - g0) * k / 64.0;
      const double exact = area_below(st, t - 2.0 * st.h) / st.area;
      w.bulge = std::max(w.bulge, std::abs(cdf(t) - exact));
      w.tent = std::max(w.tent, std::abs(tent_cdf(t, g0, g1, g2) - exact));
    }
  }
  return w;
}

TEST(BulgeCdf, FollowsTheExactAreaShareFarCloserThanTheTent) {
  for (const auto& [f1, f2] : {std::pair{Vec3(0, 0, 0), Vec3(0, 0, 0)},
                               std::pair{Vec3(-0.3, 0.1, 0), Vec3(0.25, -0.1, 0)}}) {
    const Worst w = worst_errors(f1, f2, 7);
    std::printf("worst share error over %d trusted triangles: bubble %.2e, tent %.2e\n", w.trusted,
                w.bulge, w.tent);
    EXPECT_GE(w.trusted, 30);
    EXPECT_LT(w.bulge, 0.2 * w.tent);
    EXPECT_LT(w.bulge, 2e-3);
  }
}

// Without deficits the bubble's CDF is the interpolant's tent, bit for bit at the ends.
TEST(BulgeCdf, WithoutDeficitsIsTheTent) {
  const double g0 = 1.0, g1 = 1.004, g2 = 1.011;
  const BulgeCdf cdf(g0, g1, g2, 0.0, 0.0, 0.0);
  EXPECT_TRUE(cdf.trusted);
  for (int k = -2; k <= 66; ++k) {
    const double t = g0 + (g2 - g0) * k / 64.0;
    EXPECT_NEAR(cdf(t), tent_cdf(t, g0, g1, g2), 1e-14) << t;
  }
}

}  // namespace
}  // namespace ellipsis
