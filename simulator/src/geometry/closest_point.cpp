#include "ellipsis/geometry/closest_point.h"

#include <algorithm>

namespace ellipsis {

Vec3 closest_point_on_triangle(const Vec3& p, const Triangle& t) {
  const Vec3 ab = t.p1 - t.p0, ac = t.p2 - t.p0, ap = p - t.p0;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return t.p0;  // vertex region p0
  const Vec3 bp = p - t.p1;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return t.p1;  // vertex region p1
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {  // edge region p0-p1
    const double v = d1 / (d1 - d3);
    return t.p0 + v * ab;
  }
  const Vec3 cp = p - t.p2;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return t.p2;  // vertex region p2
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {  // edge region p0-p2
    const double w = d2 / (d2 - d6);
    return t.p0 + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {  // edge region p1-p2
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return t.p1 + w * (t.p2 - t.p1);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Degenerate (zero-area) triangle: the closest of the three edges' closest points.
    Vec3 best = t.p0;
    double bd = (p - t.p0).squaredNorm();
    const Vec3 e[3][2] = {{t.p0, t.p1}, {t.p1, t.p2}, {t.p2, t.p0}};
    for (const auto& seg : e) {
      const Vec3 d = seg[1] - seg[0];
      const double l2 = d.squaredNorm();
      const double u = l2 > 0.0 ? std::clamp((p - seg[0]).dot(d) / l2, 0.0, 1.0) : 0.0;
      const Vec3 x = seg[0] + u * d;
      const double dd = (p - x).squaredNorm();
      if (dd < bd) {
        bd = dd;
        best = x;
      }
    }
    return best;
  }
  const double denom = 1.0 / sum;  // face region
  return t.p0 + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace ellipsis
