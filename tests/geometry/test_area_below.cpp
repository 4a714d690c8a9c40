// area_below (the triangle's area within a spheroid, exactly) and triangle_disc_area, each
// against independent references: the integral of the section's area rate (tanh-sinh
// quadrature of EllipseSection::area_rate), the tests' own disk clipping for the sphere, and
// point counts; plus the limits and the closed forms of a disc inside a triangle and a triangle
// inside a disc.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ellipsis/geometry/disc_area.h"
#include "geometry_test_util.h"

namespace ellipsis {
namespace {

using test::AreaIntegrator;

using test::random_triangle;

TEST(DiscArea, ClosedFormsAndOrientation) {
  // A triangle far inside the disc: its own area, in either orientation.
  const double t[3][2] = {{0.1, 0.0}, {0.0, 0.2}, {-0.1, -0.1}};
  const double t_cw[3][2] = {{0.1, 0.0}, {-0.1, -0.1}, {0.0, 0.2}};
  const double area = 0.5 * std::abs((0.0 - 0.1) * (-0.1 - 0.0) - (0.2 - 0.0) * (-0.1 - 0.1));
  EXPECT_NEAR(triangle_disc_area(t, 1.0), area, 1e-16);
  EXPECT_NEAR(triangle_disc_area(t_cw, 1.0), area, 1e-16);
  // A disc inside a large triangle about it: pi r^2.
  const double big[3][2] = {{-10.0, -10.0}, {10.0, -10.0}, {0.0, 10.0}};
  EXPECT_NEAR(triangle_disc_area(big, 0.5), std::numbers::pi * 0.25, 1e-14);
  // A right triangle with its right angle at the centre, legs beyond the circle: a quarter disc.
  const double quarter[3][2] = {{0.0, 0.0}, {3.0, 0.0}, {0.0, 3.0}};
  EXPECT_NEAR(triangle_disc_area(quarter, 1.0), 0.25 * std::numbers::pi, 1e-15);
  // Disjoint, and no radius.
  const double away[3][2] = {{2.0, 2.0}, {3.0, 2.0}, {2.0, 3.0}};
  EXPECT_EQ(triangle_disc_area(away, 1.0), 0.0);
  EXPECT_EQ(triangle_disc_area(t, 0.0), 0.0);
}

TEST(DiscArea, RandomTrianglesAgainstPointCounts) {
  // Stratified points over the triangle (barycentric grid of n^2 cells): the share inside the
  // disc within the count's resolution (the boundary crosses O(n) of n^2 cells).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5), ur(0.05, 1.5);
  constexpr int kN = 400;
  for (int c = 0; c < 40; ++c) {
    double p[3][2];
    for (auto& v : p) v[0] = u(rng), v[1] = u(rng);
    const double r = ur(rng);
    const double area = 0.5 * std::abs((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) -
                                       (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
    long inside = 0, total = 0;
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j) {
        double a = (i + 0.5) / kN, b = (j + 0.5) / kN;
        if (a + b > 1.0) continue;  // the cells of the lower triangle of the unit square
        ++total;
        const double x = p[0][0] + a * (p[1][0] - p[0][0]) + b * (p[2][0] - p[0][0]);
        const double y = p[0][1] + a * (p[1][1] - p[0][1]) + b * (p[2][1] - p[0][1]);
        inside += x * x + y * y <= r * r;
      }
    const double want = area * double(inside) / double(total);
    EXPECT_NEAR(triangle_disc_area(p, r), want, 4.0 * area / kN) << "case " << c;
  }
}

TEST(AreaBelow, SphereMatchesTheTestsDiskClipping) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const Triangle tri = random_triangle(rng, 1.0);
    const Vec3 s = test::random_in_cube(rng, 1.0);
    const SectionSetup st = prepare_section(Foci(s, s), tri);
    const double tau = st.range.min + (st.range.max - st.range.min) * u(rng);
    EXPECT_NEAR(area_below(st, tau), test::triangle_ball_area(tri, s, 0.5 * tau),
                1e-12 * tri.area())
        << "case " << i;
  }
}

TEST(AreaBelow, SpheroidIsTheIntegralOfTheAreaRate) {
  // d area_below / d delta = area_rate: the quadrature of the rate from the range's start.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  AreaIntegrator q(16);
  for (int i = 0; i < 200; ++i) {
    const Triangle tri = random_triangle(rng, 1.0);
    const Foci f(test::random_in_cube(rng, 1.5), test::random_in_cube(rng, 1.5));
    const SectionSetup st = prepare_section(f, tri);
    const double tau = st.range.min + (st.range.max - st.range.min) * u(rng);
    const double want = q.integrate(f, tri, st, st.range.min, tau, 1e-11 * tri.area());
    EXPECT_NEAR(area_below(st, tau - 2.0 * f.h), want, 1e-7 * tri.area()) << "case " << i;
  }
}

TEST(AreaBelow, LimitsAndMonotone) {
  std::mt19937_64 rng(14);
  for (int i = 0; i < 100; ++i) {
    const Triangle tri = random_triangle(rng, 1.0);
    const Foci f = i % 2 ? Foci(test::random_in_cube(rng, 1.5), test::random_in_cube(rng, 1.5))
                         : Foci(Vec3(0.1, 0.2, -1.0), Vec3(0.1, 0.2, -1.0));
    const SectionSetup st = prepare_section(f, tri);
    EXPECT_EQ(area_below(st, st.excess_min), 0.0);
    EXPECT_EQ(area_below(st, st.excess_max), st.area);
    double prev = 0.0;
    for (int k = 1; k < 64; ++k) {
      const double d = st.excess_min + (st.excess_max - st.excess_min) * k / 64.0;
      const double a = area_below(st, d);
      EXPECT_GE(a, prev - 1e-13 * st.area) << "case " << i << " step " << k;
      EXPECT_LE(a, st.area);
      prev = a;
    }
  }
}

}  // namespace
}  // namespace ellipsis
