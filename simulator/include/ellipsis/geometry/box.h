// An axis-aligned box in double precision (the BVH's node bound).
#pragma once

#include <algorithm>
#include <limits>

#include "ellipsis/geometry/triangle.h"

namespace ellipsis {

struct Box3 {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return !(lo.x() <= hi.x() && lo.y() <= hi.y() && lo.z() <= hi.z()); }
  void extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void extend(const Box3& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  Vec3 corner(int i) const {
    return Vec3((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  Vec3 centre() const { return 0.5 * (lo + hi); }
  // Half the surface area (the SAH cost only needs it up to a constant factor).
  double half_area() const {
    if (empty()) return 0.0;
    const Vec3 d = hi - lo;
    return d.x() * d.y() + d.y() * d.z() + d.z() * d.x();
  }
  static Box3 of(const Triangle& t) {
    Box3 b;
    b.extend(t.p0);
    b.extend(t.p1);
    b.extend(t.p2);
    return b;
  }
};

}  // namespace ellipsis
