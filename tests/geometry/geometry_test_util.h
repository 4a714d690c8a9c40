// Shared helpers of the geometry tests: quadrature of the area identity, an exact disk-triangle
// intersection area (the independent twin for the sphere case), random configurations.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "ellipsis/geometry/arc_sampling.h"
#include "ellipsis/geometry/ellipse_section.h"
#include "ellipsis/geometry/path_length.h"

namespace ellipsis::test {

// Gauss-Legendre nodes/weights on [0, 1] (Newton on P_n; Golub-Welsch not needed for n <= 64).
struct GaussLegendre {
  std::vector<double> x, w;
  explicit GaussLegendre(int n) : x(n), w(n) {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
      double dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = 0.0;
        for (int k = 1; k <= n; ++k) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
        }
        dp = n * (z * p0 - p1) / (z * z - 1.0);
        const double dz = p0 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = 0.5 * (1.0 - z);
      w[i] = 1.0 / ((1.0 - z * z) * dp * dp);  // = 2/((1-z^2) P'^2) scaled by 1/2 for [0,1]
    }
  }
};

// Integral of area_rate over [t0, t1] in the excess variable delta = tau - 2h, by tanh-sinh
// (double-exponential) panels: their nodes crowd doubly exponentially into both ends, which
// resolves the square-root onsets and near-end spikes (an in-plane needle, a breakpoint one ulp
// away) without knowing where they are. The step-h and step-2h sums share nodes; where they
// disagree by more than the panel's share of the tolerance the panel is halved.
class AreaIntegrator {
 public:
  explicit AreaIntegrator(int /*unused: kept for call compatibility*/ = 0) {
    constexpr double kH = 1.0 / 8.0;
    for (int k = -kSteps; k <= kSteps; ++k) {
      const double t = k * kH;
      const double sh = 0.5 * std::numbers::pi * std::sinh(t);
      const double e = std::exp(-2.0 * std::abs(sh));
      // Distance of the node from its nearer end, as a fraction of the panel: 1/(1 + e^{2|sh|}).
      m_frac[k + kSteps] = e / (1.0 + e);
      m_left[k + kSteps] = t < 0.0;
      const double ch = std::cosh(sh);
      m_w[k + kSteps] = kH * 0.25 * std::numbers::pi * std::cosh(t) / (ch * ch);
    }
  }

  // The integration variable is the excess delta = tau - 2h (full precision for needles).
  double rate(const SectionSetup& s, double delta) const {
    EllipseSection sec;
    return compute_section_excess(s, delta, &sec) ? sec.area_rate() : 0.0;
  }
  // Fine (step h) and coarse (step 2h) tanh-sinh sums over [t0, t1].
  void panel(const SectionSetup& s, double t0, double t1, double* fine, double* coarse) const {
    const double len = t1 - t0;
    double f = 0.0, c = 0.0;
    for (int i = 0; i < 2 * kSteps + 1; ++i) {
      const double x = m_left[i] ? t0 + len * m_frac[i] : t1 - len * m_frac[i];
      const double v = m_w[i] * rate(s, x) * len;
      f += v;
      if ((i - kSteps) % 2 == 0) c += 2.0 * v;
    }
    *fine = f;
    *coarse = c;
  }
  double adaptive(const SectionSetup& s, double t0, double t1, double tol_per_len, int depth,
                  int* budget) const {
    double f, c;
    panel(s, t0, t1, &f, &c);
    --*budget;
    const double m = 0.5 * (t0 + t1);
    if (std::abs(f - c) <= tol_per_len * (t1 - t0) || depth <= 0 || *budget <= 0 ||
        !(m > t0 && m < t1)) {
      return f;
    }
    return adaptive(s, t0, m, tol_per_len, depth - 1, budget) +
           adaptive(s, m, t1, tol_per_len, depth - 1, budget);
  }
  double adaptive(const SectionSetup& s, double t0, double t1, double tol_per_len) const {
    int budget = 400;
    return adaptive(s, t0, t1, tol_per_len, 60, &budget);
  }

  // Integral over [t0, t1] with breakpoints at every topology event of the clipped section:
  // the vertex values, the edge minima and the triangle minimum.
  double integrate(const Foci& f, const Triangle& tri, const SectionSetup& s, double t0, double t1,
                   double abs_tol) const {
    const double th = 2.0 * f.h;
    // Full range requested: integrate over the exact excess range.
    const bool full = t0 <= s.range.min && t1 >= s.range.max;
    // Breakpoints in the excess form (Foci::excess), which keeps them exact for needles: the
    // window ends, the vertex values and the values at the edge and plane minimisers.
    Vec3 m[5];
    const int count = path_length_minimisers(f.f1, f.f2, tri, m);
    std::array<double, 10> bp;
    bp.fill(s.excess_max);
    bp[0] = s.excess_min;
    bp[1] = f.excess(tri.p0);
    bp[2] = f.excess(tri.p1);
    bp[3] = f.excess(tri.p2);
    for (int i = 0; i < count; ++i) bp[4 + i] = f.excess(m[i]);
    std::sort(bp.begin(), bp.end());
    double total = 0.0;
    double lo = full ? s.excess_min : std::max(t0 - th, s.excess_min);
    const double hi = full ? s.excess_max : std::min(t1 - th, s.excess_max);
    if (!(hi > lo)) return 0.0;
    const double tol_per_len = abs_tol / (hi - lo);
    for (double b : bp) {
      if (b <= lo) continue;
      const double e = std::min(b, hi);
      if (e > lo) total += adaptive(s, lo, e, tol_per_len);
      lo = e;
      if (lo >= hi) break;
    }
    if (hi > lo) total += adaptive(s, lo, hi, tol_per_len);
    return total;
  }

 private:
  static constexpr int kSteps = 32;  // t in [-4, 4]: nodes reach 1e-37 of the panel from its ends
  std::array<double, 2 * kSteps + 1> m_frac{}, m_w{};
  std::array<bool, 2 * kSteps + 1> m_left{};
};

// Signed area of triangle (0, a, b) intersected with the disk of radius r about the origin (2D).
inline double disk_wedge_area(double ax, double ay, double bx, double by, double r) {
  auto sector = [r](double px, double py, double qx, double qy) {
    return 0.5 * r * r * std::atan2(px * qy - py * qx, px * qx + py * qy);
  };
  auto tri = [](double px, double py, double qx, double qy) { return 0.5 * (px * qy - py * qx); };
  const double dx = bx - ax, dy = by - ay;
  const double A = dx * dx + dy * dy, B = ax * dx + ay * dy, C = ax * ax + ay * ay - r * r;
  if (A == 0.0) return 0.0;
  const double disc = B * B - A * C;
  const bool a_in = C <= 0.0, b_in = bx * bx + by * by <= r * r;
  if (disc <= 0.0) return sector(ax, ay, bx, by);
  const double sq = std::sqrt(disc);
  const double s0 = std::clamp((-B - sq) / A, 0.0, 1.0), s1 = std::clamp((-B + sq) / A, 0.0, 1.0);
  const double p0x = ax + s0 * dx, p0y = ay + s0 * dy, p1x = ax + s1 * dx, p1y = ay + s1 * dy;
  if (a_in && b_in) return tri(ax, ay, bx, by);
  // Outside part a -> p0 (sector), inside p0 -> p1 (triangle), outside p1 -> b (sector).
  return sector(ax, ay, p0x, p0y) + tri(p0x, p0y, p1x, p1y) + sector(p1x, p1y, bx, by);
}

// Area of (triangle in 3D) intersected with the ball of radius R about s: exact.
inline double triangle_ball_area(const Triangle& t, const Vec3& s, double R) {
  const Vec3 n = t.normal();
  const double dn = n.dot(t.p0 - s);
  if (R * R <= dn * dn) return 0.0;
  const double r = std::sqrt(R * R - dn * dn);
  const Vec3 o = s + dn * n;
  Vec3 e1 = (t.p1 - t.p0).normalized();
  Vec3 e2 = n.cross(e1);
  const Vec3* p[3] = {&t.p0, &t.p1, &t.p2};
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 a = *p[i] - o, b = *p[(i + 1) % 3] - o;
    sum += disk_wedge_area(a.dot(e1), a.dot(e2), b.dot(e1), b.dot(e2), r);
  }
  return std::abs(sum);
}

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vec3 v(g(rng), g(rng), g(rng));
  const double n = v.norm();
  return n > 0.0 ? Vec3(v / n) : Vec3::UnitX();
}

inline Vec3 random_in_cube(std::mt19937_64& rng, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  return Vec3(u(rng), u(rng), u(rng));
}

inline Triangle random_triangle(std::mt19937_64& rng, double half) {
  return {random_in_cube(rng, half), random_in_cube(rng, half), random_in_cube(rng, half)};
}

// Relative area-identity error of one configuration over the full range.
inline double area_identity_error(const AreaIntegrator& q, const Foci& f, const Triangle& tri,
                                  double rel_tol = 1e-9) {
  const SectionSetup s = prepare_section(f, tri);
  const double area = tri.area();
  if (!(area > 0.0)) return 0.0;
  const double got = q.integrate(f, tri, s, s.range.min, s.range.max, rel_tol * area);
  return std::abs(got - area) / area;
}

}  // namespace ellipsis::test
