#include "ellipsis/geometry/path_length.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ellipsis {

namespace {

// The parameter t in [0, 1] of L's minimiser over the segment p + t d (l2 = |d|^2).
double segment_minimiser(const Vec3& f1, const Vec3& f2, const Vec3& p, const Vec3& d, double l2) {
  if (!(l2 > 0.0)) return 0.0;
  // Unfolding: with t_i the foot parameters and r_i the distances of the foci from the line,
  // the line minimiser is t* = (t1 r2 + t2 r1) / (r1 + r2); L is convex along the line, so the
  // segment minimiser is t* clamped to [0, 1].
  const double t1 = (f1 - p).dot(d) / l2;
  const double t2 = (f2 - p).dot(d) / l2;
  const double r1 = (f1 - p - t1 * d).norm();
  const double r2 = (f2 - p - t2 * d).norm();
  const double rs = r1 + r2;
  double t = rs > 0.0 ? (t1 * r2 + t2 * r1) / rs : 0.5 * (t1 + t2);
  if (!(t > 0.0)) t = 0.0;  // also maps NaN to 0
  if (t > 1.0) t = 1.0;
  return t;
}

}  // namespace

double segment_path_length_min(const Vec3& f1, const Vec3& f2, const Vec3& p, const Vec3& q,
                               Vec3* argmin) {
  const Vec3 d = q - p;
  const Vec3 x = p + segment_minimiser(f1, f2, p, d, d.squaredNorm()) * d;
  if (argmin) *argmin = x;
  return path_length(f1, f2, x);
}

namespace {

// The minimiser of L over the whole plane through p0 with unit normal n: the point where
// f1 -> f2 (or f1 -> mirror image of f2, when both are on the same side) meets the plane.
// Returns false for a zero normal. When both foci lie in the plane there is a segment of
// minimisers; f1 and f2 are then both candidates (second returned via *alt).
bool plane_minimiser(const Vec3& f1, const Vec3& f2, const Vec3& p0, const Vec3& n, Vec3* x,
                     Vec3* alt, bool* has_alt) {
  *has_alt = false;
  const double d1 = n.dot(f1 - p0);
  const double d2 = n.dot(f2 - p0);
  if (d1 * d2 > 0.0) {
    const Vec3 f2m = f2 - 2.0 * d2 * n;
    *x = f1 + (f2m - f1) * (d1 / (d1 + d2));
  } else if (d1 != d2) {
    *x = f1 + (f2 - f1) * (d1 / (d1 - d2));
  } else {
    *x = f1 - d1 * n;
    *alt = f2 - d2 * n;
    *has_alt = true;
  }
  return true;
}

bool inside_triangle(const Triangle& tri, const Vec3& c, const Vec3& x) {
  return c.dot((tri.p1 - tri.p0).cross(x - tri.p0)) >= 0.0 &&
         c.dot((tri.p2 - tri.p1).cross(x - tri.p1)) >= 0.0 &&
         c.dot((tri.p0 - tri.p2).cross(x - tri.p2)) >= 0.0;
}

// The plane minimiser(s) of path_length_minimisers that fall inside the triangle (c its
// accurate_cross), into out[0..2); their count.
int plane_minimisers(const Vec3& f1, const Vec3& f2, const Triangle& tri, const Vec3& c,
                     Vec3 out[2]) {
  const double cn = c.norm();
  if (!(cn > 0.0)) return 0;
  Vec3 x, alt;
  bool has_alt = false;
  plane_minimiser(f1, f2, tri.p0, c / cn, &x, &alt, &has_alt);
  int count = 0;
  if (inside_triangle(tri, c, x)) out[count++] = x;
  if (has_alt && inside_triangle(tri, c, alt)) out[count++] = alt;
  return count;
}

}  // namespace

int path_length_minimisers(const Vec3& f1, const Vec3& f2, const Triangle& tri, Vec3 out[5]) {
  return path_length_minimisers(f1, f2, tri, tri.accurate_cross(), out);
}

int path_length_minimisers(const Vec3& f1, const Vec3& f2, const Triangle& tri, const Vec3& c,
                           Vec3 out[5]) {
  // The edges' minimisers as segment_path_length_min finds them, without its evaluation of L.
  const Vec3* p[3] = {&tri.p0, &tri.p1, &tri.p2};
  for (int e = 0; e < 3; ++e) {
    const Vec3 d = *p[(e + 1) % 3] - *p[e];
    out[e] = *p[e] + segment_minimiser(f1, f2, *p[e], d, d.squaredNorm()) * d;
  }
  return 3 + plane_minimisers(f1, f2, tri, c, out + 3);
}

PathLengthRange path_length_range(const Vec3& f1, const Vec3& f2, const Triangle& tri) {
  return path_length_range(f1, f2, tri, tri.accurate_cross());
}

PathLengthRange path_length_range(const Vec3& f1, const Vec3& f2, const Triangle& tri,
                                  const Vec3& cross) {
  // The minimisers of path_length_minimisers, each evaluated once: an edge's minimiser at its
  // start (t = 0: x = p exactly) or at its end (x == q) takes that vertex's value, the same
  // number the evaluation would give. Far foci put most edge minimisers at a vertex.
  const Vec3* p[3] = {&tri.p0, &tri.p1, &tri.p2};
  const double v[3] = {path_length(f1, f2, tri.p0), path_length(f1, f2, tri.p1),
                       path_length(f1, f2, tri.p2)};
  PathLengthRange r;
  r.max = std::max({v[0], v[1], v[2]});
  double mn = r.max;
  for (int e = 0; e < 3; ++e) {
    const int b = (e + 1) % 3;
    const Vec3 d = *p[b] - *p[e];
    const double t = segment_minimiser(f1, f2, *p[e], d, d.squaredNorm());
    if (t == 0.0) {
      mn = std::min(mn, v[e]);
      continue;
    }
    const Vec3 x = *p[e] + t * d;
    mn = std::min(mn, x == *p[b] ? v[b] : path_length(f1, f2, x));
  }
  Vec3 x[2];
  const int count = plane_minimisers(f1, f2, tri, cross, x);
  for (int i = 0; i < count; ++i) mn = std::min(mn, path_length(f1, f2, x[i]));
  r.min = mn;
  return r;
}

namespace {

// Does the segment [p, q] meet the closed box? (Slab test.)
bool segment_meets_box(const Vec3& p, const Vec3& q, const Box3& b) {
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = q[k] - p[k];
    if (d == 0.0) {
      if (p[k] < b.lo[k] || p[k] > b.hi[k]) return false;
      continue;
    }
    double ta = (b.lo[k] - p[k]) / d, tb = (b.hi[k] - p[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

PathLengthRange path_length_range(const Vec3& f1, const Vec3& f2, const Box3& box) {
  PathLengthRange r;
  r.max = 0.0;
  for (int i = 0; i < 8; ++i) r.max = std::max(r.max, path_length(f1, f2, box.corner(i)));
  if (segment_meets_box(f1, f2, box)) {
    r.min = std::min((f2 - f1).norm(), r.max);
    return r;
  }
  // Otherwise the minimiser is on the boundary: on a face's interior or on one of the 12 edges.
  double mn = r.max;
  for (int i = 0; i < 8; ++i) {
    for (int k = 0; k < 3; ++k) {
      const int j = i | (1 << k);
      if (j != i) mn = std::min(mn, segment_path_length_min(f1, f2, box.corner(i), box.corner(j)));
    }
  }
  for (int k = 0; k < 3; ++k) {
    for (int side = 0; side < 2; ++side) {
      const double w = side ? box.hi[k] : box.lo[k];
      Vec3 n = Vec3::Zero();
      n[k] = 1.0;
      Vec3 p0 = box.lo;
      p0[k] = w;
      Vec3 x, alt;
      bool has_alt = false;
      plane_minimiser(f1, f2, p0, n, &x, &alt, &has_alt);
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      auto in_face = [&](const Vec3& y) {
        return y[i] >= box.lo[i] && y[i] <= box.hi[i] && y[j] >= box.lo[j] && y[j] <= box.hi[j];
      };
      x[k] = w;
      if (in_face(x)) mn = std::min(mn, path_length(f1, f2, x));
      if (has_alt) {
        alt[k] = w;
        if (in_face(alt)) mn = std::min(mn, path_length(f1, f2, alt));
      }
    }
  }
  r.min = mn;
  return r;
}

PathLengthRange path_length_bounds_fast(const Vec3& f1, const Vec3& f2, const Box3& box) {
  // Nearest point: clamp; farthest corner: per axis the face farther from the point. Per axis
  // in scalars (the same operations in the same order as the vector form, so the same bits):
  // the vector temporaries' stores and reloads stalled the cluster query of a 10^6-triangle mesh.
  double near1 = 0.0, near2 = 0.0, far1 = 0.0, far2 = 0.0;  // squared distances
  for (int k = 0; k < 3; ++k) {
    const double lo = box.lo[k], hi = box.hi[k], c = 0.5 * (lo + hi);
    const double n1 = std::min(std::max(f1[k], lo), hi) - f1[k];
    const double n2 = std::min(std::max(f2[k], lo), hi) - f2[k];
    const double g1 = (f1[k] < c ? hi : lo) - f1[k];
    const double g2 = (f2[k] < c ? hi : lo) - f2[k];
    near1 += n1 * n1;
    near2 += n2 * n2;
    far1 += g1 * g1;
    far2 += g2 * g2;
  }
  PathLengthRange r;
  r.min = std::sqrt(near1) + std::sqrt(near2);
  r.max = std::sqrt(far1) + std::sqrt(far2);
  return r;
}

}  // namespace ellipsis
