// The B-spline bump (core/bspline_bump.h): its CDF against the integral of its density and
// against the convolution of three uniforms by brute force, its moments, and the step at sigma 0.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ellipsis/core/bspline_bump.h"

namespace ellipsis {
namespace {

TEST(BSplineBump, CdfIsTheIntegralOfItsDensityWithTheGivenMoments) {
  const double mean = 1.7, sigma = 0.03;
  const BSplineBump b(mean, sigma);
  // Midpoint integration of the density over [mean - 4 sigma, t], at every 1/8 sigma.
  const int kSteps = 64000;
  const double lo = mean - 4 * sigma, hi = mean + 4 * sigma, h = (hi - lo) / kSteps;
  double mass = 0, m1 = 0, m2 = 0;
  for (int i = 0; i < kSteps; ++i) {
    const double t = lo + (i + 0.5) * h, p = b.pdf(t) * h;
    mass += p;
    m1 += t * p;
    m2 += t * t * p;
    if ((i + 1) % 1000 == 0) {
      EXPECT_NEAR(b.cdf(lo + (i + 1) * h), mass, 1e-7) << i;
    }
  }
  EXPECT_NEAR(mass, 1.0, 1e-7);
  EXPECT_NEAR(m1, mean, 1e-9);
  EXPECT_NEAR(std::sqrt(m2 - m1 * m1), sigma, 1e-7);
  // Support mean +- 3 sigma, symmetric, continuous at the knots.
  EXPECT_EQ(b.cdf(mean - 3 * sigma - 1e-12), 0.0);
  EXPECT_EQ(b.cdf(mean + 3 * sigma + 1e-12), 1.0);
  EXPECT_NEAR(b.cdf(mean), 0.5, 1e-15);
  for (double x : {0.3, 1.0, 1.9, 2.6})
    EXPECT_NEAR(b.cdf(mean - x * sigma) + b.cdf(mean + x * sigma), 1.0, 1e-14) << x;
  for (double knot : {-1.0, 1.0})
    EXPECT_NEAR(b.cdf(mean + knot * sigma - 1e-13), b.cdf(mean + knot * sigma + 1e-13), 1e-10);
}

TEST(BSplineBump, IsTheSumOfThreeUniforms) {
  // mean + (U1 + U2 + U3 - 3/2) h with h = 2 sigma: the empirical CDF against cdf() (5 sigma).
  const double mean = -0.4, sigma = 0.5, h = 2 * sigma;
  const BSplineBump b(mean, sigma);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int kN = 400000;
  const double probes[] = {-1.5, -1.2, -0.7, -0.4, -0.1, 0.3, 0.8};
  int below[7] = {};
  for (int i = 0; i < kN; ++i) {
    const double x = mean + (u(rng) + u(rng) + u(rng) - 1.5) * h;
    for (int p = 0; p < 7; ++p) below[p] += x < probes[p];
  }
  for (int p = 0; p < 7; ++p) {
    const double f = b.cdf(probes[p]), se = std::sqrt(f * (1 - f) / kN) + 1e-12;
    EXPECT_NEAR(double(below[p]) / kN, f, 5 * se) << probes[p];
  }
}

TEST(BSplineBump, ZeroWidthIsAStep) {
  const BSplineBump b(2.0, 0.0);
  EXPECT_EQ(b.cdf(1.999), 0.0);
  EXPECT_EQ(b.cdf(2.0), 1.0);
  EXPECT_EQ(b.pdf(2.0), 0.0);
}

}  // namespace
}  // namespace ellipsis
