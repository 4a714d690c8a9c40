// The point of a triangle closest to a given point (Ericson, "Real-Time Collision Detection",
// 2005, section 5.1.5: Voronoi regions of the vertices, edges and face). For the confocal sphere
// (f1 = f2 = s) it gives the exact path-length range of a triangle in a few dozen flops:
// min = 2 |s - closest|, max = 2 max_i |s - p_i| (the function is convex).
#pragma once

#include <algorithm>
#include <cmath>

#include "ellipsis/geometry/path_length.h"
#include "ellipsis/geometry/triangle.h"

namespace ellipsis {

Vec3 closest_point_on_triangle(const Vec3& p, const Triangle& tri);

// Exact range of 2|x - s| over the triangle (the path-length range for f1 = f2 = s).
inline PathLengthRange sphere_path_length_range(const Vec3& s, const Triangle& tri) {
  PathLengthRange r;
  r.min = 2.0 * (closest_point_on_triangle(s, tri) - s).norm();
  const double m2 = std::max({(tri.p0 - s).squaredNorm(), (tri.p1 - s).squaredNorm(),
                              (tri.p2 - s).squaredNorm()});
  r.max = 2.0 * std::sqrt(m2);
  if (r.min > r.max) r.min = r.max;
  return r;
}

}  // namespace ellipsis
