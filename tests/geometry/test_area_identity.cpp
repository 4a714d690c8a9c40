// Area identity: the (tau, phi) measure integrated over the arcs and over tau reproduces the
// triangle's area, and over a sub-range the area of the part with path length in that range.
#include <gtest/gtest.h>

#include <random>

#include "geometry_test_util.h"

namespace ellipsis {
namespace {

using test::AreaIntegrator;

using test::random_triangle;

TEST(AreaIdentity, FullRangeRandomSpheroids) {
  std::mt19937_64 rng(1);
  AreaIntegrator q(16);
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    const Triangle tri = random_triangle(rng, 1.0);
    const Foci f(test::random_in_cube(rng, 1.5), test::random_in_cube(rng, 1.5));
    const double err = test::area_identity_error(q, f, tri, 1e-10);
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-6) << "case " << i;
  }
  RecordProperty("worst", std::to_string(worst));
}

TEST(AreaIdentity, FullRangeRandomSpheres) {
  std::mt19937_64 rng(2);
  AreaIntegrator q(16);
  for (int i = 0; i < 300; ++i) {
    const Triangle tri = random_triangle(rng, 1.0);
    const Vec3 s = test::random_in_cube(rng, 1.5);
    ASSERT_LE(test::area_identity_error(q, Foci(s, s), tri, 1e-10), 1e-6) << "case " << i;
  }
}

// Sphere: the part of the triangle with |x - s| in [r0, r1] is the triangle minus a disk, whose
// area is computed exactly and independently (segment-circle clipping).
TEST(AreaIdentity, SphereSubRangeMatchesExactDiskClipping) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  AreaIntegrator q(16);
  for (int i = 0; i < 300; ++i) {
    const Triangle tri = random_triangle(rng, 1.0);
    const Vec3 s = test::random_in_cube(rng, 1.0);
    const Foci f(s, s);
    const SectionSetup st = prepare_section(f, tri);
    const double lo = st.range.min, hi = st.range.max;
    double t0 = lo + (hi - lo) * u(rng), t1 = lo + (hi - lo) * u(rng);
    if (t0 > t1) std::swap(t0, t1);
    const double want =
        test::triangle_ball_area(tri, s, 0.5 * t1) - test::triangle_ball_area(tri, s, 0.5 * t0);
    const double got = q.integrate(f, tri, st, t0, t1, 1e-11 * tri.area());
    ASSERT_NEAR(got, want, 1e-7 * tri.area()) << "case " << i;
  }
}

// General spheroid: Monte Carlo over the triangle with a 5-sigma bound.
TEST(AreaIdentity, SpheroidSubRangeMatchesMonteCarlo) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  AreaIntegrator q(16);
  constexpr int kSamples = 40000;
  for (int i = 0; i < 40; ++i) {
    const Triangle tri = random_triangle(rng, 1.0);
    const Foci f(test::random_in_cube(rng, 1.0), test::random_in_cube(rng, 1.0));
    const SectionSetup st = prepare_section(f, tri);
    const double lo = st.range.min, hi = st.range.max;
    const double t0 = lo + (hi - lo) * 0.5 * u(rng);
    const double t1 = t0 + (hi - t0) * (0.2 + 0.6 * u(rng));
    int hits = 0;
    for (int k = 0; k < kSamples; ++k) {
      double b1 = u(rng), b2 = u(rng);
      if (b1 + b2 > 1.0) {
        b1 = 1.0 - b1;
        b2 = 1.0 - b2;
      }
      const double L = f.path_length(tri.at(b1, b2));
      hits += (L >= t0 && L < t1);
    }
    const double p = double(hits) / kSamples;
    const double sigma = std::sqrt(std::max(p * (1.0 - p), 1.0 / kSamples) / kSamples);
    const double got = q.integrate(f, tri, st, t0, t1, 1e-10 * tri.area()) / tri.area();
    ASSERT_NEAR(got, p, 5.0 * sigma) << "case " << i;
  }
}

}  // namespace
}  // namespace ellipsis
