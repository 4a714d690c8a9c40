// arc_cosine against the long-double acosl (an independent, more precise reference): within
// 2 ulp of the true value everywhere on [-1, 1], exact at the ends and at 0, and sharp around
// the branch point 1/2 where its two forms meet.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ellipsis/geometry/arc_cosine.h"

namespace ellipsis {
namespace {

// |arc_cosine(x) - acos(x)| in units of the double ulp at acos(x).
double ulp_error(double x) {
  const long double exact = std::acos(static_cast<long double>(x));
  const double rounded = static_cast<double>(exact);
  const double ulp = std::nextafter(rounded, 4.0) - rounded;
  return static_cast<double>(std::abs(static_cast<long double>(arc_cosine(x)) - exact)) / ulp;
}

TEST(ArcCosine, WithinTwoUlpOnRandomArguments) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 2000000; ++i) worst = std::max(worst, ulp_error(u(rng)));
  EXPECT_LE(worst, 2.0);
  EXPECT_GT(worst, 0.0);  // not std::acos itself by accident: a different rounding somewhere
}

TEST(ArcCosine, WithinTwoUlpNearTheEndsAndTheBranchPoint) {
  double worst = 0.0;
  // Geometric approach to +-1 and 0 (where the result's ulp shrinks or the forms switch).
  for (double d = 0.5; d > 1e-300; d *= 0.97) {
    for (double x : {1.0 - d, -1.0 + d, d, -d}) worst = std::max(worst, ulp_error(x));
  }
  // Both sides of the switch at |x| = 1/2, a few hundred ulp each way.
  for (double x : {0.5, -0.5}) {
    double lo = x, hi = x;
    for (int i = 0; i < 300; ++i) {
      lo = std::nextafter(lo, 0.0);
      hi = std::nextafter(hi, 2.0 * x);
      worst = std::max({worst, ulp_error(lo), ulp_error(hi)});
    }
  }
  EXPECT_LE(worst, 2.0);
}

TEST(ArcCosine, ExactAtTheEndsAndZero) {
  EXPECT_EQ(arc_cosine(1.0), 0.0);
  EXPECT_EQ(arc_cosine(-1.0), std::numbers::pi);
  EXPECT_EQ(arc_cosine(0.0), 0.5 * std::numbers::pi);
  EXPECT_EQ(arc_cosine(-0.0), 0.5 * std::numbers::pi);
}

TEST(ArcCosine, MonotoneOnAFineGrid) {
  // The section's arcs take beta = acos(gamma) as a half-width: a decreasing gamma must never
  // give a narrower arc. Checked over 10^6 steps of 2e-6.
  double prev = arc_cosine(-1.0);
  for (int i = 1; i <= 1000000; ++i) {
    const double x = -1.0 + 2e-6 * i;
    const double v = arc_cosine(std::min(x, 1.0));
    ASSERT_LE(v, prev) << "at " << x;
    prev = v;
  }
}

}  // namespace
}  // namespace ellipsis
