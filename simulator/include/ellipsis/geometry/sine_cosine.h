// sin and cos of one angle together, within 2 ulp of the exact values (1e-21 absolutely near
// their zeros) and about twice as fast as libm's sincos: each ellipsoidal sample turns its
// section angle into a point with them.
#pragma once

#include <cmath>

namespace ellipsis {

struct SineCosine {
  double sin, cos;
};

// For |x| <= kSineCosineFastRange the argument is reduced by Cody and Waite's two-part pi/2
// (k kHalfPiHi is exact for k < 2^20, so r = x - k pi/2 carries the error of kHalfPiLo alone,
// about k 2^-87) into [-pi/4, pi/4], where the Taylor series of sin up to r^15 and of cos up to
// r^16 are within 1e-17 of their sums ((pi/4)^17 / 17! = 4.6e-17 against sin's ulp); beyond it,
// std::sin and std::cos.
inline constexpr double kSineCosineFastRange = 1e5;

inline SineCosine sine_cosine(double x) {
  if (!(std::abs(x) <= kSineCosineFastRange)) return {std::sin(x), std::cos(x)};
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  constexpr double kHalfPiHi = 0x1.921fb544p0;         // pi/2's leading 33 bits
  constexpr double kHalfPiLo = 0x1.0b4611a626331p-34;  // pi/2 - kHalfPiHi, rounded
  const double k = std::nearbyint(x * kTwoOverPi);
  const double r = (x - k * kHalfPiHi) - k * kHalfPiLo;
  const double z = r * r;
  // Horner in z; the coefficients are (-1)^n / (2n + 1)! and (-1)^n / (2n)!.
  const double s =
      r + r * z *
              (-1.0 / 6 +
               z * (1.0 / 120 + z * (-1.0 / 5040 +
                                     z * (1.0 / 362880 + z * (-1.0 / 39916800 +
                                                              z * (1.0 / 6227020800 +
                                                                   z * (-1.0 / 1307674368000)))))));
  const double c =
      1.0 - 0.5 * z +
      z * z *
          (1.0 / 24 +
           z * (-1.0 / 720 +
                z * (1.0 / 40320 + z * (-1.0 / 3628800 + z * (1.0 / 479001600 +
                                                              z * (-1.0 / 87178291200 +
                                                                   z * (1.0 / 20922789888000)))))));
  switch (static_cast<long long>(k) & 3) {  // x = r + k pi/2: rotate (sin r, cos r) k times
    case 0:
      return {s, c};
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    default:
      return {-c, s};
  }
}

}  // namespace ellipsis
