// An independent numerical reference for the confocal 3-bounce transient of a planar convex
// polygon (optionally minus a convex shadow polygon in the same plane): polar coordinates
// around the foot point q of the scan point s on the polygon's plane, each ray from q clipped to
// the polygon as a 1-D interval (no circle/ellipse clipping, so nothing is shared with the
// geometry kernel), midpoint rule in the angle and 8-point Gauss-Legendre in the radius per bin.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace ellipsis::test {

using V3 = Eigen::Vector3d;

struct Interval {
  double lo = 0, hi = -1;
  bool empty() const { return !(hi > lo); }
};

// Interval of t >= 0 with q + t u inside the convex polygon (2-D, counter-clockwise or not).
inline Interval clip_ray(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q,
                         const Eigen::Vector2d& u) {
  // Orientation-independent: inside = same side of every edge as the polygon's centroid.
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : poly) c += p;
  c /= double(poly.size());
  double lo = 0.0, hi = 1e300;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    Eigen::Vector2d n(-(b - a).y(), (b - a).x());
    if (n.dot(c - a) < 0) n = -n;  // inward
    const double num = n.dot(q - a), den = n.dot(u);  // inside: num + t den >= 0
    if (std::abs(den) < 1e-300) {
      if (num < 0) return {};
      continue;
    }
    const double t = -num / den;
    if (den > 0) lo = std::max(lo, t);
    else hi = std::min(hi, t);
  }
  return {lo, hi};
}

struct PatchReference {
  double rho_w = 1.0, rho = 1.0;
  int angle_steps = 8192;

  // Bin values for bins [t_start + k dt, t_start + (k+1) dt) of wall-to-wall length 2|x - s|.
  std::vector<double> bins(const V3& s, const std::vector<V3>& polygon,
                           const std::vector<V3>& shadow, double t_start, double dt,
                           int nbins) const {
    const V3 n = (polygon[1] - polygon[0]).cross(polygon[2] - polygon[0]).normalized();
    const V3 e1 = (polygon[1] - polygon[0]).normalized();
    const V3 e2 = n.cross(e1);
    const double h = std::abs(n.dot(s - polygon[0]));
    const V3 q = s - n.dot(s - polygon[0]) * n;
    auto to2 = [&](const V3& p) { return Eigen::Vector2d(e1.dot(p - q), e2.dot(p - q)); };
    std::vector<Eigen::Vector2d> poly, shad;
    for (const V3& p : polygon) poly.push_back(to2(p));
    for (const V3& p : shadow) shad.push_back(to2(p));
    const double k = (rho_w / std::numbers::pi) * (rho_w / std::numbers::pi) * (rho / std::numbers::pi);
    static constexpr double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                     -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                     0.7966664774136267,  0.9602898564975363};
    static constexpr double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066278221960,
                                     0.3626837833783620, 0.3626837833783620, 0.3137066278221960,
                                     0.2223810344533745, 0.1012285362903763};
    std::vector<double> out(nbins, 0.0);
    // The angles the polygon covers seen from q: the whole circle if q is inside, otherwise the
    // (< pi) arc spanned by its vertices, so that small or distant patches get every step.
    double th0 = 0.0, th1 = 2 * std::numbers::pi;
    if (clip_ray(poly, Eigen::Vector2d::Zero(), Eigen::Vector2d(1, 0)).lo > 0.0 ||
        clip_ray(poly, Eigen::Vector2d::Zero(), Eigen::Vector2d(1, 0)).empty()) {
      Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
      for (const auto& p : poly) centroid += p;
      const double ref = std::atan2(centroid.y(), centroid.x());
      double lo = 1e9, hi = -1e9;
      for (const auto& p : poly) {
        double a = std::atan2(p.y(), p.x()) - ref;
        a = std::remainder(a, 2 * std::numbers::pi);
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
      th0 = ref + lo;
      th1 = ref + hi;
    }
    const double dth = (th1 - th0) / angle_steps;
    for (int it = 0; it < angle_steps; ++it) {
      const double th = th0 + (it + 0.5) * dth;
      const Eigen::Vector2d u(std::cos(th), std::sin(th));
      const Interval in = clip_ray(poly, Eigen::Vector2d::Zero(), u);
      if (in.empty()) continue;
      Interval sh = shad.empty() ? Interval{} : clip_ray(shad, Eigen::Vector2d::Zero(), u);
      const V3 dir = std::cos(th) * e1 + std::sin(th) * e2;
      // Pieces of [in] minus [sh].
      std::array<Interval, 2> pieces{in, Interval{}};
      if (!sh.empty()) {
        pieces[0] = {in.lo, std::min(in.hi, sh.lo)};
        pieces[1] = {std::max(in.lo, sh.hi), in.hi};
      }
      for (int b = 0; b < nbins; ++b) {
        const double r0 = (t_start + b * dt) / 2, r1 = (t_start + (b + 1) * dt) / 2;
        if (r1 <= h) continue;
        const double p0 = r0 > h ? std::sqrt(r0 * r0 - h * h) : 0.0;
        const double p1 = std::sqrt(r1 * r1 - h * h);
        for (const Interval& piece : pieces) {
          const double a = std::max(piece.lo, p0), c = std::min(piece.hi, p1);
          if (!(c > a)) continue;
          double acc = 0;
          for (int g = 0; g < 8; ++g) {
            const double r = 0.5 * (a + c) + 0.5 * (c - a) * gx[g];
            const V3 x = q + r * dir;
            const V3 d = x - s;
            const double d2 = d.squaredNorm(), dl = std::sqrt(d2);
            const double cs = std::max(0.0, d.z() / dl), cx = std::abs(n.dot(d)) / dl;
            acc += gw[g] * k * cs * cs * cx * cx / (d2 * d2) * r;
          }
          out[b] += acc * 0.5 * (c - a) * dth;
        }
      }
    }
    return out;
  }
};

// Corners of a quad as the config places it: position + R (±w/2, ±h/2, 0), R = Rz Ry Rx.
inline std::vector<V3> quad_corners(const V3& position, const std::array<double, 3>& rot_deg,
                                    double w, double h) {
  const double k = std::numbers::pi / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(rot_deg[2] * k, V3::UnitZ()) *
                             Eigen::AngleAxisd(rot_deg[1] * k, V3::UnitY()) *
                             Eigen::AngleAxisd(rot_deg[0] * k, V3::UnitX()))
                                .toRotationMatrix();
  return {position + r * V3(-w / 2, -h / 2, 0), position + r * V3(w / 2, -h / 2, 0),
          position + r * V3(w / 2, h / 2, 0), position + r * V3(-w / 2, h / 2, 0)};
}

}  // namespace ellipsis::test
