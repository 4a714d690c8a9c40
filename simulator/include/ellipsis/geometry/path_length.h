// The path-length function L(x) = |x - f1| + |x - f2| and its exact range over a segment, a
// triangle and an axis-aligned box.
//
// L is convex, so its maximum over a convex polytope is at a vertex; its minimum is found by
// "unfolding": over a line, rotate f2 about the line into the half-plane opposite f1 and the
// minimiser is where the straight segment f1-f2' meets the line; over a plane, reflect f2 through
// the plane when both foci lie on the same side. Every minimum is returned as the value of L at
// an actual point of the set, so it is exact up to rounding (a few ulp of the scene's scale).
#pragma once

#include "ellipsis/geometry/box.h"
#include "ellipsis/geometry/triangle.h"

namespace ellipsis {

struct PathLengthRange {
  double min = 0.0;
  double max = 0.0;
  // Closed-interval overlap with [tau0, tau1].
  bool meets(double tau0, double tau1) const { return min <= tau1 && max >= tau0; }
};

inline double path_length(const Vec3& f1, const Vec3& f2, const Vec3& x) {
  return (x - f1).norm() + (x - f2).norm();
}

// Exact min of L over the segment [p, q]; also returns the minimiser in *argmin if given.
double segment_path_length_min(const Vec3& f1, const Vec3& f2, const Vec3& p, const Vec3& q,
                               Vec3* argmin = nullptr);

// The points of a triangle where L can take its minimum: the three edge minimisers, and the
// plane minimiser(s) when they fall inside. Writes 3 to 5 points to out and returns the count;
// min L over the triangle is min L over them (so the minimum can be evaluated in any form of
// L, e.g. Foci::excess).
int path_length_minimisers(const Vec3& f1, const Vec3& f2, const Triangle& tri, Vec3 out[5]);
// The same with the triangle's accurate_cross() already at hand.
int path_length_minimisers(const Vec3& f1, const Vec3& f2, const Triangle& tri, const Vec3& cross,
                           Vec3 out[5]);

// Exact range of L over a (closed) triangle, degenerate ones included.
PathLengthRange path_length_range(const Vec3& f1, const Vec3& f2, const Triangle& tri);
// The same with the triangle's accurate_cross() already at hand (the same bits).
PathLengthRange path_length_range(const Vec3& f1, const Vec3& f2, const Triangle& tri,
                                  const Vec3& cross);

// Exact range of L over a box (min over the six faces unless the segment f1-f2 meets the box).
PathLengthRange path_length_range(const Vec3& f1, const Vec3& f2, const Box3& box);

// Cheap conservative range over a box: [dist(f1,B) + dist(f2,B), far(f1,B) + far(f2,B)] where
// far is the distance to the farthest corner. Contains the exact range; equals it when
// f1 == f2 (the confocal sphere). Used by the BVH walk (two sqrt per bound).
PathLengthRange path_length_bounds_fast(const Vec3& f1, const Vec3& f2, const Box3& box);

}  // namespace ellipsis
