#include "ellipsis/geometry/triangle.h"

#include <algorithm>

#include "ellipsis/geometry/error_free.h"

namespace ellipsis {

Vec3 Triangle::normal() const {
  const Vec3 c = accurate_cross();
  const double n = c.norm();
  return n > 0.0 ? Vec3(c / n) : Vec3::Zero();
}

Vec3 Triangle::accurate_cross() const {
  // e1 = p1 - p0 and e2 = p2 - p0 exactly, as (s, e) pairs. The cross product of the exact
  // edges is s1 x s2 + (s1 x e2 + e1 x s2) + e1 x e2; the first term to 2 ulp by the
  // compensated difference of products, the correction in plain arithmetic (its own error is
  // eps^2 |e1| |e2|), the last term below eps^2 |e1| |e2| and dropped.
  DoubleSum e1[3], e2[3];
  for (int k = 0; k < 3; ++k) {
    e1[k] = two_diff(p1[k], p0[k]);
    e2[k] = two_diff(p2[k], p0[k]);
  }
  Vec3 c;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;  // c_k = e1_i e2_j - e1_j e2_i
    const double main = difference_of_products(e1[i].s, e2[j].s, e1[j].s, e2[i].s);
    const double corr =
        (e1[i].s * e2[j].e + e1[i].e * e2[j].s) - (e1[j].s * e2[i].e + e1[j].e * e2[i].s);
    c[k] = main + corr;
  }
  return c;
}

double Triangle::diameter() const {
  return std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
}

}  // namespace ellipsis
