#include "ellipsis/geometry/arc_set.h"

#include <algorithm>
#include <cmath>

namespace ellipsis {

// |x| beyond the fast paths of wrap() (arc_set.h): the floor form.
double ArcSet::wrap_far(double x) {
  double r = x - kTwoPi * std::floor(x / kTwoPi);
  if (!(r >= 0.0) || r >= kTwoPi) r = 0.0;  // rounding can land exactly on 2 pi
  return r;
}

void ArcSet::intersect(double start, double length) {
  if (length >= kTwoPi) return;
  if (!(length > 0.0)) {
    count = 0;
    return;
  }
  if (is_full()) {  // the first cut: the new arc itself (it may run past 2 pi), unsplit
    arcs[0] = {wrap(start), length};
    return;
  }
  std::array<Arc, kCapacity> out{};
  int n = 0;
  auto add = [&](double s, double l) {
    if (l > 0.0 && n < kCapacity) out[n++] = {wrap(s), l};
  };
  for (int i = 0; i < count; ++i) {
    const Arc p = arcs[i];
    // The new arc relative to this piece's start: [d, d + length], d in [0, 2 pi).
    const double d = wrap(start - p.start);
    if (d < p.length) add(p.start + d, std::min(d + length, p.length) - d);
    if (d + length > kTwoPi) add(p.start, std::min(d + length - kTwoPi, p.length));
  }
  arcs = out;
  count = n;
}

}  // namespace ellipsis
