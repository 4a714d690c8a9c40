#include "ellipsis/geometry/arc_sampling.h"

#include <algorithm>
#include <cmath>

#include "ellipsis/geometry/sine_cosine.h"

namespace ellipsis {

bool sample_arcs(const EllipseSection& sec, double u, ArcSample* out) {
  *out = ArcSample{};
  const ArcSet& arcs = sec.arcs;
  const double total = arcs.total_angle();
  if (arcs.count == 0 || !(total > 0.0)) return false;
  double t = std::clamp(u, 0.0, 1.0) * total;
  int i = 0;
  for (; i + 1 < arcs.count && t >= arcs.arcs[i].length; ++i) t -= arcs.arcs[i].length;
  const Arc& arc = arcs.arcs[i];
  const double phi = arc.start + std::clamp(t, 0.0, arc.length);
  const SineCosine sc = sine_cosine(phi);  // one pair for both
  const double cp = sc.cos, sp = sc.sin;
  out->phi = phi;
  out->x = sec.point(cp, sp);
  out->pdf_angle = 1.0 / total;
  out->measure = sec.measure_cos(cp);
  return true;
}

double coarea_jacobian(const Vec3& f1, const Vec3& f2, const Vec3& n, const Vec3& x) {
  const Vec3 r1 = x - f1, r2 = x - f2;
  const double l1 = r1.norm(), l2 = r2.norm();
  Vec3 w = Vec3::Zero();
  if (l1 > 0.0) w += r1 / l1;
  if (l2 > 0.0) w += r2 / l2;
  const Vec3 pw = w - w.dot(n) * n;
  const double len = pw.norm();
  return len > 1e-300 ? std::min(1.0 / len, 1e300) : 1e300;
}

double estimate_contribution(const EllipseSection& sec, const Vec3& f1, const Vec3& f2,
                             int points_per_arc) {
  const int k = std::clamp(points_per_arc, 1, 8);
  const double d1n = sec.n.dot(f1 - sec.centre);
  const double d2n = sec.n.dot(f2 - sec.centre);
  // |cos_1 cos_2| / (d1^2 d2^2) = |d1n d2n| / (d1^3 d2^3). The distance floor (relative to the
  // spheroid's size) only guards the 0/0 of a point on a focus; it never binds on valid arcs.
  const double floor2 = 1e-24 * sec.a * sec.a;
  double sum = 0.0;
  for (int i = 0; i < sec.arcs.count; ++i) {
    const Arc& arc = sec.arcs.arcs[i];
    const double w = arc.length / k;
    for (int j = 0; j < k; ++j) {
      const double p0 = arc.start + j * w;
      const Vec3 x = sec.point(p0 + 0.5 * w);
      const double q1 = std::max((x - f1).squaredNorm(), floor2);
      const double q2 = std::max((x - f2).squaredNorm(), floor2);
      const double g = std::abs(d1n * d2n) / (q1 * std::sqrt(q1) * q2 * std::sqrt(q2));
      sum += g * sec.measure_integral(p0, p0 + w);
    }
  }
  return std::isfinite(sum) ? sum : 1e300;
}

}  // namespace ellipsis
