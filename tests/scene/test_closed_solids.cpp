// Closed solids (scene/closed_solids.h): which faces bound a solid and which way they face.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "ellipsis/scene/closed_solids.h"
#include "ellipsis/scene/scene.h"

namespace ellipsis {
namespace {

using Face = std::array<std::uint32_t, 3>;

// A tetrahedron around `c` with outward normals (p1 - p0) x (p2 - p0); `unwelded` repeats its
// corners for every face (as a mesh file with split normals does).
void add_tetrahedron(Scene& s, const Vec3& c, std::uint32_t object, bool unwelded = false,
                     bool inward = false) {
  const std::array<Vec3, 4> v{c + Vec3(0, 0, 0), c + Vec3(0.1, 0, 0), c + Vec3(0, 0.1, 0),
                              c + Vec3(0, 0, 0.1)};
  const std::array<Face, 4> faces{Face{0, 2, 1}, Face{0, 1, 3}, Face{0, 3, 2}, Face{1, 2, 3}};
  const std::uint32_t base = std::uint32_t(s.vertices.size());
  if (!unwelded) s.vertices.insert(s.vertices.end(), v.begin(), v.end());
  for (Face f : faces) {
    if (inward) std::swap(f[1], f[2]);
    if (unwelded) {
      const std::uint32_t b = std::uint32_t(s.vertices.size());
      for (std::uint32_t i : f) s.vertices.push_back(v[i]);
      s.faces.push_back({b, b + 1, b + 2});
    } else {
      s.faces.push_back({base + f[0], base + f[1], base + f[2]});
    }
    s.albedo.push_back(0.5);
    s.object.push_back(object);
  }
}

std::vector<std::int8_t> sides_of(const Scene& s, std::size_t first, std::size_t count) {
  const std::vector<std::int8_t> all = closed_solid_sides(s);
  return {all.begin() + std::ptrdiff_t(first), all.begin() + std::ptrdiff_t(first + count)};
}

const std::vector<std::int8_t> kOut(4, 1), kIn(4, -1), kOpen(4, 0);

TEST(ClosedSolids, TetrahedraAndTheirOrientation) {
  // The winding's orientation is checked independently: the enclosed volume of the outward one.
  Scene s;
  add_tetrahedron(s, Vec3(0, 0, 1), 0);
  double v6 = 0;
  for (std::size_t f = 0; f < 4; ++f) {
    const Triangle t = s.triangle(f);
    v6 += t.p0.dot(t.p1.cross(t.p2));
  }
  ASSERT_NEAR(v6, 1e-3, 1e-12);  // 6 x (0.1^3 / 6)
  add_tetrahedron(s, Vec3(1, 0, 1), 1, /*unwelded=*/true);
  add_tetrahedron(s, Vec3(2, 0, 1), 2, false, /*inward=*/true);
  // Two components of one object, one wound inward: each has its own sign.
  add_tetrahedron(s, Vec3(3, 0, 1), 3);
  add_tetrahedron(s, Vec3(4, 0, 1), 3, false, true);
  EXPECT_EQ(sides_of(s, 0, 4), kOut);
  EXPECT_EQ(sides_of(s, 4, 4), kOut) << "welded by position";
  EXPECT_EQ(sides_of(s, 8, 4), kIn);
  EXPECT_EQ(sides_of(s, 12, 4), kOut);
  EXPECT_EQ(sides_of(s, 16, 4), kIn);
}

TEST(ClosedSolids, OpenOrInconsistentComponentsAreNotSolids) {
  Scene s;
  add_tetrahedron(s, Vec3(0, 0, 1), 0);
  s.faces.pop_back();  // a hole
  s.albedo.pop_back();
  s.object.pop_back();
  const std::size_t flipped = s.faces.size();
  add_tetrahedron(s, Vec3(1, 0, 1), 1);
  std::swap(s.faces[flipped][1], s.faces[flipped][2]);  // one face wound against the others
  const std::size_t next = s.faces.size();
  add_tetrahedron(s, Vec3(2, 0, 1), 2);
  // A fifth face on an edge of the third (three faces on one edge), and a closed fourth.
  const std::uint32_t b = s.faces[next][0];
  s.vertices.push_back(Vec3(2.05, -0.1, 1.0));
  s.faces.push_back({b, b + 1, std::uint32_t(s.vertices.size() - 1)});
  s.albedo.push_back(0.5);
  s.object.push_back(2);
  add_tetrahedron(s, Vec3(3, 0, 1), 3);
  const std::vector<std::int8_t> sides = closed_solid_sides(s);
  ASSERT_EQ(sides.size(), s.faces.size());
  for (std::size_t f = 0; f + 4 < s.faces.size(); ++f) EXPECT_EQ(sides[f], 0) << "face " << f;
  EXPECT_EQ(sides_of(s, s.faces.size() - 4, 4), kOut);
}

TEST(ClosedSolids, ObjectsAreNotJoinedAcrossTheirBoundaries) {
  // Two open halves of one surface in different objects stay open: an object is a solid on its
  // own or not at all (a shared position does not weld across objects).
  Scene s;
  add_tetrahedron(s, Vec3(0, 0, 1), 0);
  s.object[2] = s.object[3] = 1;
  EXPECT_EQ(sides_of(s, 0, 4), kOpen);
}

TEST(ClosedSolids, ShapesAndTheBunnyAreClosedAndOutward) {
  const std::string text =
      "scene: {objects: [{shape: box, size: [0.3, 0.2, 0.25], position: [0.1, 0, 0.6]},"
      " {shape: sphere, size: 0.2, position: [0, 0.4, 0.8], tessellation: 2},"
      " {shape: quad, size: [0.2, 0.2], position: [-0.4, 0, 0.6]},"
      " {shape: mesh, mesh: configs/meshes/bunny.obj, position: [0.4, 0, 0.7], scale: 0.052}]}\n";
  auto doc = ConfigDocument::load_string(text, "scene.yaml");
  doc->set_base_dir(ELLIPSIS_SOURCE_DIR);
  const Scene scene = build_scene(parse_render_config(ConfigNode::root(doc)));
  const std::vector<std::int8_t> sides = closed_solid_sides(scene);
  std::array<std::array<int, 3>, 4> count{};  // per object: faces at -1, 0, +1
  for (std::size_t f = 0; f < sides.size(); ++f) ++count.at(scene.object[f])[sides[f] + 1];
  for (int o : {0, 1, 3}) {
    EXPECT_GT(count[o][2], 0) << "object " << o;
    EXPECT_EQ(count[o][0] + count[o][1], 0) << "object " << o;
  }
  EXPECT_EQ(count[3][2], 3674);
  EXPECT_EQ(count[2][1], 2) << "a quad bounds nothing";
}

}  // namespace
}  // namespace ellipsis
