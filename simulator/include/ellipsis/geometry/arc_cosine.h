// arccos to within 2 ulp of std::acos, about a third cheaper: it cuts every ellipse section
// against its triangle's edges (one per edge and section, the hot path of each ellipsoidal
// sample and rate-model node; glibc's acos was 11 % of a 32-sample bunny render).
#pragma once

#include <cmath>

namespace ellipsis {

namespace detail {

// P(z) with asin(s) = s + s z P(z), z = s^2, s in [0, 1/2]: a degree-11 Chebyshev interpolant
// of (asin(sqrt z) / sqrt z - 1) / z on [0, 1/4] in the power basis (docs/tools/
// fit_arc_cosine.py derives it; |P - f| <= 3.3e-16, which enters asin times s z <= 1/8).
// Estrin's scheme: three levels of products instead of eleven dependent ones.
inline double asin_series(double z) {
  constexpr double c0 = 0x1.5555555555551p-3, c1 = 0x1.3333333336cf3p-4, c2 = 0x1.6db6db6844fdfp-5,
                   c3 = 0x1.f1c71f9b107c7p-6, c4 = 0x1.6e8b2a5240c04p-6, c5 = 0x1.1c594f9ad4d19p-6,
                   c6 = 0x1.c8707e4f40dfcp-7, c7 = 0x1.85324f169317bp-7, c8 = 0x1.febf70c86241fp-8,
                   c9 = 0x1.073aca254053ap-6, c10 = -0x1.620da70754f3ap-7,
                   c11 = 0x1.ce3d376b475b8p-6;
  const double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const double q0 = (c0 + c1 * z) + (c2 + c3 * z) * z2;
  const double q1 = (c4 + c5 * z) + (c6 + c7 * z) * z2;
  const double q2 = (c8 + c9 * z) + (c10 + c11 * z) * z2;
  return q0 + q1 * z4 + q2 * z8;
}

}  // namespace detail

// arccos(x) for x in [-1, 1] (the caller's range: NaN or |x| > 1 give unspecified values).
// |x| <= 1/2: pi/2 - asin(x), with pi/2 split in two so the subtraction stays within an ulp;
// beyond: acos(|x|) = 2 asin(sqrt((1 - |x|) / 2)), whose argument is again <= 1/2 and exact
// (1 - |x| is exact there), and acos(-y) = pi - acos(y).
inline double arc_cosine(double x) {
  constexpr double kHalfPiHi = 0x1.921fb54442d18p0;    // pi/2 rounded to double
  constexpr double kHalfPiLo = 0x1.1a62633145c07p-54;  // pi/2 - kHalfPiHi
  const double ax = std::abs(x);
  if (ax <= 0.5) {
    const double z = x * x;
    return kHalfPiHi - (x + (x * z * detail::asin_series(z) - kHalfPiLo));
  }
  const double z = 0.5 * (1.0 - ax);
  const double s = std::sqrt(z);
  const double r = 2.0 * (s + s * z * detail::asin_series(z));
  return x > 0.0 ? r : (kHalfPiHi - r + kHalfPiHi) + 2.0 * kHalfPiLo;
}

}  // namespace ellipsis
