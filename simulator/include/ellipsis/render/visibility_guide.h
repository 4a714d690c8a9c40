// The visibility guide of the ellipsoidal estimator (ellipsoidal.cpp). Its triangle choice is
// proportional to a proxy that is blind to occlusion, so on a self-occluding mesh a large share
// of the samples would go to triangles a wall spot cannot see (on the bunny about half the
// candidate area). A guide belongs to one grid of wall spots (the sensor grid, or the laser
// grid): it traces, from a coarse lattice of "anchor" spots, one ray to every triangle's
// centroid, and gives, for any spot of the grid and triangle, the bilinear interpolation of
// those bits among the four anchors around the spot, floored at kFloor. Only triangles small
// against their distance (diameter < kSmall x distance) are guided; others count as visible.
// Near-visibility: where the four anchors say hidden but an anchor one lattice step further out
// (the 4 x 4 block around the spot) sees the triangle, the spot may well see it too (shadow edges
// move between anchors): it gets kNearVisible instead of the floor. Without that, a triangle
// seen from the spot but not from its four anchors is picked 1/kFloor times too rarely, and its
// samples are the renders' fireflies (on the bunny the worst bin is off 3 x less with it).
// kFloor = 0.2 rather than 0.05 halved the bunny's worst bin again (8 samples 148 % -> 71 %, 56
// samples 96 % -> 22 %, 3-4 seeds each) at the same rel L2 and 99.9th percentile: the hidden
// triangles' extra picks cost less than the rare visible samples they had carried.
// A path l -> x -> s needs both legs free: its guide weight is the laser grid's weight at l
// times the sensor grid's at s, or the one weight where l = s (the two legs are one segment).
//
// It is an importance heuristic only: the estimator multiplies its pick weights by it, the pick
// probability stays > 0 for every triangle (the floor), and each sample's own visibility is
// still decided by its own ray, so the estimate stays unbiased however wrong the guide is.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ellipsis/geometry/triangle.h"
#include "ellipsis/render/capture_geometry.h"

namespace ellipsis {

class EmbreeScene;

class VisibilityGuide {
 public:
  static constexpr double kFloor = 0.2;
  static constexpr double kNearVisible = 0.5;
  static constexpr double kSmall = 0.2;

  // No guide: weight() is 1 everywhere.
  VisibilityGuide() = default;
  // Anchors every `stride`-th spot along each grid axis (and the last), with the smallest
  // stride whose rays (anchors x centroids) fit in max_rays; no guide (weight 1) when even one
  // anchor per grid corner would exceed 4 x max_rays. A 1 x 1 grid is its own anchor.
  // max_rays is capped at 5e7 (one byte per ray).
  // Triangles whose diameter is not below kSmall x their distance from an anchor count as
  // visible from it (one centroid says little about a large triangle).
  VisibilityGuide(const EmbreeScene& rays, const SpotGrid& grid, const std::vector<Vec3>& centroids,
                  const std::vector<double>& diameters, double max_rays);

  // The same guide restricted to triangles ids[0..): its triangle j is ids[j], with the same
  // weights bit for bit. For lookups in another order than the triangles' (a mesh's cluster
  // representatives, in cluster order: reading the full guide at their scattered ids missed the
  // cache on nearly every read).
  VisibilityGuide subset(const std::vector<std::uint32_t>& ids) const;

  bool empty() const { return m_bits.empty(); }
  int stride() const { return m_stride; }
  // The anchors a guide of `targets` triangles on `grid` with max_rays gets (the constructor's
  // lattice), without tracing: 0 where it would be no guide.
  static std::size_t anchors(const SpotGrid& grid, std::size_t targets, double max_rays);
  // In [kFloor, 1]: the interpolated visibility of triangle `triangle` from spot `point`, at
  // least kNearVisible where an anchor of the spot's 4 x 4 block sees it.
  double weight(std::size_t point, std::uint32_t triangle) const {
    if (m_bits.empty()) return 1.0;
    const Cell& c = m_cells[point];
    double v = 0.0;
    for (int q = 0; q < 4; ++q)
      v += c.w[q] * m_bits[std::size_t(c.anchor[q]) * m_triangles + triangle];
    if (v < kNearVisible && m_near[std::size_t(c.block) * m_triangles + triangle])
      return kNearVisible;
    return v > kFloor ? v : kFloor;
  }

 private:
  void build_near(std::size_t anchors_x, std::size_t anchors_y);
  struct Cell {  // a scan point's four anchors and bilinear weights, and its 4 x 4 block
    std::array<std::uint32_t, 4> anchor;
    std::array<double, 4> w;
    std::uint32_t block;
  };
  std::size_t m_triangles = 0;
  int m_stride = 0;
  std::vector<std::uint8_t> m_bits;  // anchor-major, one byte per (anchor, triangle)
  std::vector<std::uint8_t> m_near;  // block-major: any anchor of the block sees the triangle
  std::vector<Cell> m_cells;         // per spot
};

}  // namespace ellipsis
