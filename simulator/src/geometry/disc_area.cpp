#include "ellipsis/geometry/disc_area.h"

#include <algorithm>
#include <cmath>

namespace ellipsis {

namespace {

// Signed area of the disc (radius r, centre the origin) inside the triangle (origin, a, b):
// positive when a -> b turns counter-clockwise about the origin.
double edge_disc_area(const double a[2], const double b[2], double r) {
  const double r2 = r * r;
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double dd = dx * dx + dy * dy;
  // Where |a + t (b - a)| = r: t^2 dd + 2 t (a.d) + |a|^2 - r^2 = 0.
  double ts[4] = {0.0, 0.0, 0.0, 1.0};
  int n = 1;
  if (dd > 0.0) {
    const double ad = a[0] * dx + a[1] * dy;
    const double disc = ad * ad - dd * (a[0] * a[0] + a[1] * a[1] - r2);
    if (disc > 0.0) {
      const double sq = std::sqrt(disc);
      // The roots without cancellation: q = -(ad + sign(ad) sq), t = q / dd and c / q.
      const double q = ad >= 0.0 ? -(ad + sq) : -(ad - sq);
      double t1 = q / dd, t2 = q != 0.0 ? (a[0] * a[0] + a[1] * a[1] - r2) / q : t1;
      if (t1 > t2) std::swap(t1, t2);
      if (t1 > 0.0 && t1 < 1.0) ts[n++] = t1;
      if (t2 > 0.0 && t2 < 1.0) ts[n++] = t2;
    }
  }
  ts[n++] = 1.0;
  double area = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    const double p[2] = {a[0] + ts[i] * dx, a[1] + ts[i] * dy};
    const double q[2] = {a[0] + ts[i + 1] * dx, a[1] + ts[i + 1] * dy};
    const double cross = p[0] * q[1] - p[1] * q[0];
    const double tm = 0.5 * (ts[i] + ts[i + 1]);
    const double mx = a[0] + tm * dx, my = a[1] + tm * dy;
    if (mx * mx + my * my <= r2) {
      area += 0.5 * cross;  // the piece is inside the circle: its triangle with the origin
    } else {
      area += 0.5 * r2 * std::atan2(cross, p[0] * q[0] + p[1] * q[1]);  // outside: a sector
    }
  }
  return area;
}

}  // namespace

double triangle_disc_area(const double p[3][2], double radius) {
  if (!(radius > 0.0)) return 0.0;
  double s = 0.0;
  for (int i = 0; i < 3; ++i) s += edge_disc_area(p[i], p[(i + 1) % 3], radius);
  return std::abs(s);
}

}  // namespace ellipsis
