// An indexed triangle mesh in double precision, as loaded from a file or built by a shape.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace ellipsis {

using Vec3 = Eigen::Vector3d;

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;

  // Axis-aligned bounds of the vertices (lo, hi); zero for an empty mesh.
  std::array<Vec3, 2> bounds() const;
};

// `levels` rounds of midpoint subdivision: every triangle becomes four in its own plane (its
// edges' midpoints shared with the neighbours, so a closed mesh stays closed). The surface, and
// so every transient of it, is unchanged; the triangle count grows 4^levels. For measuring what
// the triangle count alone costs.
TriangleMesh subdivide_midpoints(const TriangleMesh& mesh, int levels);

}  // namespace ellipsis
