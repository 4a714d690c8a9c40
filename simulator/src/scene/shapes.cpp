#include "ellipsis/scene/shapes.h"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>

namespace ellipsis {

TriangleMesh make_quad(double width, double height) {
  TriangleMesh m;
  const double hx = width / 2, hy = height / 2;
  m.vertices = {Vec3(-hx, -hy, 0), Vec3(hx, -hy, 0), Vec3(hx, hy, 0), Vec3(-hx, hy, 0)};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TriangleMesh make_disk(double radius, int segments) {
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, 0);
  for (int i = 0; i < segments; ++i) {
    const double phi = 2 * std::numbers::pi * i / segments;
    m.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), 0);
  }
  for (int i = 0; i < segments; ++i)
    m.faces.push_back({0, std::uint32_t(1 + i), std::uint32_t(1 + (i + 1) % segments)});
  return m;
}

TriangleMesh make_box(double sx, double sy, double sz) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * sx, (i & 2 ? 0.5 : -0.5) * sy,
                            (i & 4 ? 0.5 : -0.5) * sz);
  // Two triangles per face, outward winding.
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // z-, z+
             {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // y-, y+
             {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // x-, x+
  return m;
}

TriangleMesh make_sphere(double radius, int subdivisions) {
  TriangleMesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const Vec3 ico[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                        {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const Vec3& v : ico) m.vertices.push_back(v.normalized());
  m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      const auto id = std::uint32_t(m.vertices.size() - 1);
      midpoints.emplace(key, id);
      return id;
    };
    std::vector<std::array<std::uint32_t, 3>> faces;
    faces.reserve(m.faces.size() * 4);
    for (const auto& f : m.faces) {
      const std::uint32_t a = mid(f[0], f[1]), b = mid(f[1], f[2]), c = mid(f[2], f[0]);
      faces.push_back({f[0], a, c});
      faces.push_back({f[1], b, a});
      faces.push_back({f[2], c, b});
      faces.push_back({a, b, c});
    }
    m.faces = std::move(faces);
  }
  for (Vec3& v : m.vertices) v *= radius;
  return m;
}

Eigen::Matrix3d rotation_matrix(const std::array<double, 3>& degrees) {
  const double k = std::numbers::pi / 180.0;
  const Eigen::Matrix3d rx = Eigen::AngleAxisd(degrees[0] * k, Vec3::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(degrees[1] * k, Vec3::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(degrees[2] * k, Vec3::UnitZ()).toRotationMatrix();
  return rz * ry * rx;
}

}  // namespace ellipsis
