// sine_cosine against the long-double sinl and cosl (independent and more precise): within
// 2 ulp, or 1e-21 absolutely at the zeros where the reduction's k 2^-87 dominates a tiny result;
// the fallback beyond the fast range is libm's own; the quadrant turns exact at k pi/2.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ellipsis/geometry/sine_cosine.h"

namespace ellipsis {
namespace {

// |got - exact| in units of max(ulp(exact), the absolute floor at zeros).
double error_units(double got, long double exact) {
  const double e = static_cast<double>(exact);
  const double ulp = std::nextafter(std::abs(e), 1e300) - std::abs(e);
  constexpr double kAbsoluteFloor = 1e-21 / 2.0;  // 2 units = 1e-21
  return static_cast<double>(std::abs(static_cast<long double>(got) - exact)) /
         std::max(ulp, kAbsoluteFloor);
}

double worst_error(double x) {
  const SineCosine sc = sine_cosine(x);
  const long double xl = x;
  return std::max(error_units(sc.sin, std::sin(xl)), error_units(sc.cos, std::cos(xl)));
}

TEST(SineCosine, WithinTwoUlpOverTheSectionAngles) {
  // Section angles: an arc start in [0, 2 pi) plus up to 2 pi; a margin either side.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-8.0, 16.0);
  double worst = 0.0;
  for (int i = 0; i < 2000000; ++i) worst = std::max(worst, worst_error(u(rng)));
  EXPECT_LE(worst, 2.0);
  EXPECT_GT(worst, 0.0);  // a different rounding from libm somewhere: the fast path ran
}

TEST(SineCosine, NearTheQuadrantsAndZeros) {
  double worst = 0.0;
  for (int k = -100; k <= 100; ++k) {
    double x = k * (0.5 * std::numbers::pi);
    double lo = x, hi = x;
    for (int i = 0; i < 50; ++i) {
      lo = std::nextafter(lo, -1e9);
      hi = std::nextafter(hi, 1e9);
      worst = std::max({worst, worst_error(lo), worst_error(hi)});
    }
    // The branch between quadrants, at x = (k + 1/2) pi/2.
    worst = std::max(worst, worst_error(x + 0.25 * std::numbers::pi));
  }
  for (double t = 1.0; t > 1e-300; t *= 0.9)
    worst = std::max({worst, worst_error(t), worst_error(-t)});
  EXPECT_LE(worst, 2.0);
  const SineCosine zero = sine_cosine(0.0);
  EXPECT_EQ(zero.sin, 0.0);
  EXPECT_EQ(zero.cos, 1.0);
}

TEST(SineCosine, WholeFastRangeAndTheFallbackBeyond) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-kSineCosineFastRange, kSineCosineFastRange);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) worst = std::max(worst, worst_error(u(rng)));
  EXPECT_LE(worst, 2.0);
  for (double x : {2.0 * kSineCosineFastRange, -1e300, 1e17}) {
    const SineCosine sc = sine_cosine(x);
    EXPECT_EQ(sc.sin, std::sin(x));
    EXPECT_EQ(sc.cos, std::cos(x));
  }
  EXPECT_TRUE(std::isnan(sine_cosine(std::nan("")).sin));
}

}  // namespace
}  // namespace ellipsis
