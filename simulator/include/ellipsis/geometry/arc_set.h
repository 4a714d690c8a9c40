// Angular intervals on a closed curve parametrised by an angle in [0, 2 pi): the clipped part of
// an ellipse section. Fixed capacity, no allocation.
#pragma once

#include <array>
#include <numbers>

namespace ellipsis {

struct Arc {
  double start = 0.0;   // in [0, 2 pi)
  double length = 0.0;  // in (0, 2 pi]; the arc is [start, start + length], possibly past 2 pi
};

struct ArcSet {
  static constexpr double kTwoPi = 2.0 * std::numbers::pi;
  // Three half-planes cut a closed convex curve into at most three arcs; one slot more absorbs
  // a rounding artefact without ever overflowing.
  static constexpr int kCapacity = 4;

  std::array<Arc, kCapacity> arcs{};
  int count = 0;

  double total_angle() const {
    double s = 0.0;
    for (int i = 0; i < count; ++i) s += arcs[i].length;
    return s;
  }
  bool is_full() const { return count == 1 && arcs[0].length >= kTwoPi; }

  void set_full() {
    count = 1;
    arcs[0] = {0.0, kTwoPi};
  }
  // Intersect with the arc [start, start + length] (length in [0, 2 pi]).
  void intersect(double start, double length);
  // Wraps an angle into [0, 2 pi). Inline: it runs several times per section cut, the hot path
  // of every ellipsoidal sample.
  static double wrap(double x) {
    // Fast paths for the usual |x| < 4 pi (one or two additions; the same result as the floor
    // form up to the rounding of those additions), the floor form otherwise.
    if (x >= 0.0 && x < kTwoPi) return x;
    if (x < 0.0 && x >= -kTwoPi) {
      const double r = x + kTwoPi;
      return r < kTwoPi ? r : 0.0;  // x within rounding of 0 lands on 2 pi
    }
    if (x < -kTwoPi && x >= -2.0 * kTwoPi) {  // a cut's start (> -2 pi) less an arc's start
      const double r = (x + kTwoPi) + kTwoPi;
      return r >= 0.0 && r < kTwoPi ? r : 0.0;
    }
    if (x >= kTwoPi && x < 2.0 * kTwoPi) {
      const double r = x - kTwoPi;
      return r >= 0.0 && r < kTwoPi ? r : 0.0;
    }
    return wrap_far(x);
  }

 private:
  static double wrap_far(double x);
};

}  // namespace ellipsis
