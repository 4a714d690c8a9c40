#include "ellipsis/geometry/triangle.h"

#include <algorithm>

namespace ellipsis {

Vec3 Triangle::normal() const {
  const Vec3 c = cross();
  const double n = c.norm();
  return n > 0.0 ? Vec3(c / n) : Vec3::Zero();
}

Vec3 Triangle::stable_cross() const {
  const double l0 = (p2 - p1).squaredNorm();  // opposite p0
  const double l1 = (p0 - p2).squaredNorm();  // opposite p1
  const double l2 = (p1 - p0).squaredNorm();  // opposite p2
  // (p1-p0)x(p2-p0) = (p2-p1)x(p0-p1) = (p0-p2)x(p1-p2): the same vector from each vertex.
  if (l0 >= l1 && l0 >= l2) return (p1 - p0).cross(p2 - p0);
  if (l1 >= l2) return (p2 - p1).cross(p0 - p1);
  return (p0 - p2).cross(p1 - p2);
}

double Triangle::diameter() const {
  return std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
}

}  // namespace ellipsis
