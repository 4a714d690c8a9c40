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

}  // namespace ellipsis
