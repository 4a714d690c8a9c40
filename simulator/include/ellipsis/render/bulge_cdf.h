// A small triangle's share of area below path length t, to first order in how far path length
// bulges below its linear interpolant: the pick weights of EllipsoidalConnection's tent triangles
// (docs/rendering.md, "The bubble").
//
// With vertex values g0 <= g1 <= g2 (at q0, q1, q2) the interpolant's area share below t is the
// tent's CDF. Path length is convex, so inside the triangle it lies below the interpolant, to
// second order by the quadratic that vanishes at the vertices and equals each edge's midpoint
// deficit m at its midpoint: the bubble, 4 x the sum over edges of m times the product of the
// edge's two barycentric coordinates. The area below t then grows, to first order, by the
// interpolant's density at t times the bubble's mean over level t's segment.
//
// Below g1 that segment runs from the edge q0 q1 (at its fraction a = x / (g1 - g0), x = t - g0)
// to q0 q2 (at b = x / (g2 - g0)); its barycentric coordinates are linear in the fraction along
// it, and the means of (1 - s)^2, s (1 - s), s^2 over it are 1/3, 1/6, 1/3. With il = 1 / (g1 -
// g0) and iw = 1 / (g2 - g0) the bubble's mean is x l1 + x^2 l2,
//   l1 = (m01 il + m02 iw) / 2,
//   l2 = -m01 il^2 / 3 + (m12 - m01 - m02) il iw / 6 - m02 iw^2 / 3,
// and the interpolant's density there, 2 x il iw, times the bubble (4 x that mean) adds
// 8 il iw (l1 x^2 + l2 x^3) to the tent's CDF x^2 il iw: the CDF is x^2 (p + q x) with
// p = (1 + 8 l1) il iw and q = 8 l2 il iw. Above g1 the same from q2, with y = g2 - t and m01, m12
// swapped: 1 - y^2 (r - s y). Both pieces meet at g1 (the density and the mean are continuous
// there) and reach 0 at g0 and 1 at g2.
#pragma once

#include <algorithm>

namespace ellipsis {

struct BulgeCdf {
  // Where the first order corrects the interpolant's density at the middle vertex by this share
  // or more (8 l1 or 8 u1), it may be far off: near-level edges (a piece of the tent narrower
  // than the bubble), where the CDF overshoots and a bin's share comes out at or near 0. On a
  // 2 x 2 bunny scan every bin whose share fell below half the shifted tent's was in a triangle
  // at 0.64 or more; 8 % of the bins are in triangles at 0.5 or more.
  static constexpr double kTrust = 0.5;

  double g0 = 0, g1 = 0, g2 = 0, p = 0, q = 0, r = 0, s = 0;
  bool trusted = true;  // both corrections below kTrust

  // The vertex values in increasing order (g2 > g0) and the edges' deficits between them.
  BulgeCdf(double g0_, double g1_, double g2_, double m01, double m12, double m02)
      : g0(g0_), g1(g1_), g2(g2_) {
    const double iw = 1.0 / (g2 - g0);
    const double il = g1 > g0 ? 1.0 / (g1 - g0) : 0.0, iu = g2 > g1 ? 1.0 / (g2 - g1) : 0.0;
    const double l1 = 0.5 * (m01 * il + m02 * iw);
    const double l2 =
        -m01 * il * il / 3.0 + (m12 - m01 - m02) * il * iw / 6.0 - m02 * iw * iw / 3.0;
    const double u1 = 0.5 * (m12 * iu + m02 * iw);
    const double u2 =
        -m12 * iu * iu / 3.0 + (m01 - m12 - m02) * iu * iw / 6.0 - m02 * iw * iw / 3.0;
    p = il * iw * (1.0 + 8.0 * l1);
    q = 8.0 * il * iw * l2;
    r = iu * iw * (1.0 - 8.0 * u1);
    s = 8.0 * iu * iw * u2;
    trusted = 8.0 * std::max(l1, u1) < kTrust;
  }

  // Both pieces computed and chosen by selects, so a loop over bins vectorizes.
  double operator()(double t) const {
    const double x = std::max(t, g0) - g0, y = g2 - std::min(t, g2);
    const double rise = x * x * (p + q * x), descent = 1.0 - y * y * (r - s * y);
    const double v = t < g1 ? rise : descent;
    return t <= g0 ? 0.0 : v;
  }
};

}  // namespace ellipsis
