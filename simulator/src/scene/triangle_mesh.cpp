#include "ellipsis/scene/triangle_mesh.h"

#include <unordered_map>

namespace ellipsis {

std::array<Vec3, 2> TriangleMesh::bounds() const {
  if (vertices.empty()) return {Vec3::Zero(), Vec3::Zero()};
  Vec3 lo = vertices[0], hi = vertices[0];
  for (const Vec3& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

namespace {

// One round: the midpoint of each edge once (keyed by its vertex pair), four faces per face
// with the parent's orientation (so each keeps the parent's normal).
TriangleMesh subdivide_once(const TriangleMesh& in) {
  TriangleMesh out;
  out.vertices = in.vertices;
  out.faces.reserve(4 * in.faces.size());
  std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
  midpoint.reserve(3 * in.faces.size());
  const auto mid = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
    const auto [it, added] = midpoint.try_emplace(key, std::uint32_t(out.vertices.size()));
    if (added) out.vertices.push_back(0.5 * (in.vertices[a] + in.vertices[b]));
    return it->second;
  };
  for (const auto& f : in.faces) {
    const std::uint32_t m01 = mid(f[0], f[1]), m12 = mid(f[1], f[2]), m20 = mid(f[2], f[0]);
    out.faces.push_back({f[0], m01, m20});
    out.faces.push_back({m01, f[1], m12});
    out.faces.push_back({m20, m12, f[2]});
    out.faces.push_back({m01, m12, m20});
  }
  return out;
}

}  // namespace

TriangleMesh subdivide_midpoints(const TriangleMesh& mesh, int levels) {
  TriangleMesh out = mesh;
  for (int i = 0; i < levels; ++i) out = subdivide_once(out);
  return out;
}

}  // namespace ellipsis
