// A bounding-volume hierarchy over a scene's triangles for spheroid culling.
//
// Our own binned-SAH build (16 bins, leaves of up to 4 triangles, no Embree: geometry/ is pure
// math). Nodes are stored depth first: an interior node's first child is the next node, its
// second child is at `offset`. Triangles are copied in leaf order for locality; queries report
// the caller's original triangle ids.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "ellipsis/geometry/box.h"
#include "ellipsis/geometry/triangle.h"

namespace ellipsis {

class PathLengthBvh {
 public:
  struct Node {
    Box3 box;
    uint32_t offset = 0;  // leaf: first leaf slot; interior: index of the second child
    uint32_t count = 0;   // leaf: number of triangles (> 0); interior: 0
  };

  PathLengthBvh() = default;
  explicit PathLengthBvh(std::span<const Triangle> triangles);
  // An indexed mesh (vertices + one index triple per triangle). Indices out of range are a
  // programming error of the caller and are skipped (such triangles become empty ids).
  static PathLengthBvh from_mesh(const std::vector<Vec3>& vertices,
                                 const std::vector<std::array<uint32_t, 3>>& indices);

  std::size_t size() const { return m_triangles.size(); }
  const Triangle& triangle(uint32_t id) const { return m_triangles[id]; }
  const std::vector<Triangle>& triangles() const { return m_triangles; }
  const std::vector<Node>& nodes() const { return m_nodes; }
  // Leaf slot -> original id, and the triangles in leaf-slot order.
  const std::vector<uint32_t>& order() const { return m_order; }
  const Triangle& slot_triangle(uint32_t slot) const { return m_slot_triangles[slot]; }
  // Its accurate_cross(), made once: the spheroid's exact range and section setup need it for
  // every (foci, triangle), and its compensated products cost as much as the rest of a range.
  const Vec3& slot_cross(uint32_t slot) const { return m_slot_cross[slot]; }
  double slot_diameter(uint32_t slot) const { return m_slot_diameter[slot]; }  // its longest edge
  Box3 bounds() const { return m_nodes.empty() ? Box3{} : m_nodes[0].box; }
  int depth() const { return m_depth; }

 private:
  uint32_t build(uint32_t begin, uint32_t end, int depth, std::vector<Box3>& boxes,
                 std::vector<Vec3>& centroids);

  std::vector<Triangle> m_triangles;
  std::vector<Triangle> m_slot_triangles;
  std::vector<Vec3> m_slot_cross;
  std::vector<double> m_slot_diameter;
  std::vector<uint32_t> m_order;
  std::vector<Node> m_nodes;
  int m_depth = 0;
};

}  // namespace ellipsis
