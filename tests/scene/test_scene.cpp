// Scenes: shapes (exact areas and placement), the rotation convention, mesh loading (OBJ, PLY)
// and its failures, a mesh's midpoint subdivision, zero-area triangles, Embree ray queries.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>

#include "ellipsis/scene/embree_scene.h"
#include "ellipsis/scene/mesh_loader.h"
#include "ellipsis/scene/scene.h"
#include "ellipsis/scene/shapes.h"
#include "io/io_test_util.h"

namespace ellipsis {
namespace {

double area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& f : m.faces)
    a += Triangle{m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]}.area();
  return a;
}

RenderConfig parse(const std::string& text, const std::filesystem::path& base = {}) {
  auto doc = ConfigDocument::load_string(text, "scene.yaml");
  if (!base.empty()) doc->set_base_dir(base);
  return parse_render_config(ConfigNode::root(doc));
}

std::filesystem::path temp_dir() {
  const auto d =
      std::filesystem::temp_directory_path() / ("ellipsis_test_scene_" + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  return d;
}

TEST(Shapes, ExactAreas) {
  EXPECT_NEAR(area(make_quad(0.3, 0.7)), 0.21, 1e-15);
  EXPECT_NEAR(area(make_box(0.1, 0.2, 0.3)), 2 * (0.02 + 0.03 + 0.06), 1e-15);
  const int n = 64;
  EXPECT_NEAR(area(make_disk(0.5, n)), 0.5 * n * 0.25 * std::sin(2 * std::numbers::pi / n), 1e-14);
  // Icosphere area converges to 4 pi r^2 from below.
  const double a3 = area(make_sphere(1.0, 3)), a5 = area(make_sphere(1.0, 5));
  EXPECT_LT(a3, a5);
  EXPECT_LT(a5, 4 * std::numbers::pi);
  EXPECT_NEAR(a5, 4 * std::numbers::pi, 4 * std::numbers::pi * 2e-3);
  EXPECT_EQ(make_sphere(1.0, 2).faces.size(), 20u * 16u);
}

TEST(Shapes, RotationConventionIsRzRyRx) {
  // Rz(90) maps x to y; Ry(90) maps z to x; Rx(90) maps y to z. R = Rz Ry Rx applies Rx first.
  const Eigen::Matrix3d r = rotation_matrix({90, 0, 0});
  EXPECT_NEAR((r * Vec3::UnitY() - Vec3::UnitZ()).norm(), 0, 1e-15);
  EXPECT_NEAR((rotation_matrix({0, 90, 0}) * Vec3::UnitZ() - Vec3::UnitX()).norm(), 0, 1e-15);
  EXPECT_NEAR((rotation_matrix({0, 0, 90}) * Vec3::UnitX() - Vec3::UnitY()).norm(), 0, 1e-15);
  const Eigen::Matrix3d all = rotation_matrix({90, 90, 0});
  // Rx(90) y -> z, then Ry(90) z -> x.
  EXPECT_NEAR((all * Vec3::UnitY() - Vec3::UnitX()).norm(), 0, 1e-15);
}

TEST(Scene, QuadFacesTheWallWithContractCorners) {
  const Scene s = build_scene(
      parse("scene: {objects: [{shape: quad, size: [0.4, 0.2], position: [0.1, 0.2, 0.5]}]}"));
  ASSERT_EQ(s.triangle_count(), 2u);
  for (const Vec3& v : s.vertices) {
    EXPECT_NEAR(v.z(), 0.5, 1e-15);
    EXPECT_NEAR(std::abs(v.x() - 0.1), 0.2, 1e-15);
    EXPECT_NEAR(std::abs(v.y() - 0.2), 0.1, 1e-15);
  }
  EXPECT_NEAR(std::abs(s.triangle(0).normal().z()), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.albedo[0], 0.8);
}

TEST(Scene, ObjectBehindTheWallIsAnError) {
  const RenderConfig c = parse(
      "scene: {objects: [{shape: quad, size: [1, 1], position: [0, 0, 0.2], rotation: [60, 0, "
      "0]}]}");
  try {
    build_scene(c);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.yaml:1:"), std::string::npos) << e.what();
  }
}

TEST(Mesh, ObjAndPlyLoadTheSameTriangles) {
  const auto d = temp_dir();
  std::ofstream(d / "t.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
  std::ofstream(d / "t.ply") << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                                "property float y\nproperty float z\nelement face 2\n"
                                "property list uchar int vertex_indices\nend_header\n"
                                "0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n";
  const TriangleMesh a = load_mesh(d / "t.obj", {"test"});
  const TriangleMesh b = load_mesh(d / "t.ply", {"test"});
  ASSERT_EQ(a.faces.size(), 2u);
  ASSERT_EQ(b.faces.size(), 2u);
  EXPECT_NEAR(area(a), 1.0, 1e-12);
  EXPECT_NEAR(area(b), 1.0, 1e-12);
}

TEST(Mesh, ShippedBunnyLoads) {
  const TriangleMesh m =
      load_mesh(std::filesystem::path(ELLIPSIS_SOURCE_DIR) / "configs/meshes/bunny.obj", {"test"});
  EXPECT_EQ(m.faces.size(), 3674u);
  const auto b = m.bounds();
  EXPECT_NEAR(b[1].y() - b[0].y(), 9.658, 1e-2);
}

// Midpoint subdivision keeps the surface: the bunny's area to rounding, every child in its
// parent's plane with its orientation, the count 4^levels, and a closed mesh closed (every edge
// of two faces) with V - E + F unchanged.
TEST(Mesh, MidpointSubdivisionKeepsTheSurface) {
  const TriangleMesh m =
      load_mesh(std::filesystem::path(ELLIPSIS_SOURCE_DIR) / "configs/meshes/bunny.obj", {"test"});
  const TriangleMesh s = subdivide_midpoints(m, 2);
  ASSERT_EQ(s.faces.size(), 16 * m.faces.size());
  EXPECT_NEAR(area(s), area(m), 1e-12 * area(m));
  const auto tri = [](const TriangleMesh& t, std::size_t f) {
    return Triangle{t.vertices[t.faces[f][0]], t.vertices[t.faces[f][1]],
                    t.vertices[t.faces[f][2]]};
  };
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Triangle parent = tri(m, f);
    for (std::size_t c = 16 * f; c < 16 * f + 16; ++c) {
      const Triangle child = tri(s, c);
      EXPECT_GT(child.normal().dot(parent.normal()), 1.0 - 1e-9) << f << " " << c;
      for (const Vec3& p : {child.p0, child.p1, child.p2})
        EXPECT_NEAR(parent.normal().dot(p - parent.p0), 0.0, 1e-12) << f << " " << c;
    }
  }
  const auto euler = [](const TriangleMesh& t) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const auto& f : t.faces)
      for (int k = 0; k < 3; ++k) ++edges[std::minmax(f[k], f[(k + 1) % 3])];
    int boundary = 0;
    for (const auto& [e, n] : edges) boundary += n == 1;
    return std::pair{long(t.vertices.size()) - long(edges.size()) + long(t.faces.size()), boundary};
  };
  EXPECT_EQ(euler(s).first, euler(m).first);
  // The bunny has holes: their edges split in two, every interior edge stays shared.
  EXPECT_EQ(euler(s).second, 4 * euler(m).second);
}

TEST(Scene, MeshTessellationSubdividesAndIsBounded) {
  const auto d = temp_dir();
  std::ofstream(d / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                  "f 1 2 3\n";
  const Scene s =
      build_scene(parse("scene: {objects: [{shape: mesh, mesh: tri.obj, scale: 0.1, tessellation: "
                        "3, position: [0, 0, 1]}]}",
                        d));
  EXPECT_EQ(s.triangle_count(), 64u);
  EXPECT_THROW(parse("scene: {objects: [{shape: mesh, mesh: tri.obj, tessellation: 6}]}", d),
               ConfigError);
  // 2^22 triangles at most: 4097 triangles at level 5 are refused with the count and the key.
  std::ofstream big(d / "big.obj");
  for (int i = 0; i < 4097; ++i) big << "v " << i << " 0 0\nv " << i << " 1 0\nv " << i << " 0 1\n";
  for (int i = 0; i < 4097; ++i)
    big << "f " << 3 * i + 1 << " " << 3 * i + 2 << " " << 3 * i + 3 << "\n";
  big.close();
  test::expect_input_error(
      [&] {
        build_scene(
            parse("scene: {objects: [{shape: mesh, mesh: big.obj, scale: 1e-4, tessellation: 5, "
                  "position: [0, 0, 1]}]}",
                  d));
      },
      {"scene.yaml:1", "4195328 triangles", "lower tessellation"});
}

void expect_mesh_error(const std::string& name, const std::string& content,
                       const std::string& needle) {
  const auto path = temp_dir() / name;
  if (!content.empty()) std::ofstream(path) << content;
  try {
    load_mesh(path, {"cfg.yaml", 3, 7});
    FAIL() << "expected InputError for " << name;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("cfg.yaml:3:7"), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
}

TEST(Mesh, BrokenMeshesAreLocatedErrors) {
  expect_mesh_error("missing.obj", "", "not found");
  expect_mesh_error("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no triangle faces");
  expect_mesh_error("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "not finite");
  expect_mesh_error("inf.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n", "not finite");
  expect_mesh_error("badindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "out of range");
  expect_mesh_error("garbage.ply", "ply\nthis is not a ply file\n", "cannot read mesh");
  expect_mesh_error("mesh.stl", "solid x\nendsolid x\n", "unsupported");
}

TEST(Scene, ZeroAreaTrianglesAreDroppedWithOneWarning) {
  const auto d = temp_dir();
  std::ofstream(d / "degenerate.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                                         "f 1 2 3\nf 1 2 4\nf 1 1 3\n";
  const Scene s = build_scene(
      parse("scene: {objects: [{shape: mesh, mesh: degenerate.obj, position: [0, 0, 1]}]}", d));
  EXPECT_EQ(s.triangle_count(), 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("dropped 2 zero-area triangles"), std::string::npos)
      << s.warnings[0];
}

TEST(Scene, MeshIsCentredScaledRotatedAndPlaced) {
  const auto d = temp_dir();
  std::ofstream(d / "tri.obj") << "v 10 10 10\nv 12 10 10\nv 10 14 10\n"
                                  "f 1 2 3\n";
  const Scene s =
      build_scene(parse("scene: {objects: [{shape: mesh, mesh: tri.obj, scale: 0.5, rotation: [0, "
                        "0, 90], position: [0, 0, 1]}]}",
                        d));
  // Centre (11, 12, 10) -> origin; scale 0.5; Rz(90): (x, y) -> (-y, x); then + (0, 0, 1).
  EXPECT_NEAR((s.vertices[0] - Vec3(1.0, -0.5, 1.0)).norm(), 0, 1e-14);
  EXPECT_NEAR((s.vertices[1] - Vec3(1.0, 0.5, 1.0)).norm(), 0, 1e-14);
  EXPECT_NEAR((s.vertices[2] - Vec3(-1.0, -0.5, 1.0)).norm(), 0, 1e-14);
}

TEST(Embree, IntersectAndVisibility) {
  const Scene s =
      build_scene(parse("scene: {objects: [{shape: quad, size: [1, 1], position: [0, 0, 1]},"
                        "{shape: quad, size: [0.2, 0.2], position: [0, 0, 0.5]}]}"));
  const EmbreeScene rays(s);
  const RayHit h = rays.intersect(Vec3(0.3, 0.3, 0), Vec3::UnitZ());
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t, 1.0, 1e-6);
  EXPECT_EQ(s.object[h.face], 0u);
  const RayHit h2 = rays.intersect(Vec3(0.0, 0.0, 0), Vec3::UnitZ());
  ASSERT_TRUE(h2.hit);
  EXPECT_NEAR(h2.t, 0.5, 1e-6);
  EXPECT_FALSE(rays.intersect(Vec3(0.8, 0, 0), Vec3::UnitZ()).hit);
  // A point on the back quad is hidden behind the small one from the centre, visible off-axis.
  EXPECT_FALSE(rays.visible(Vec3(0, 0, 0), Vec3(0, 0, 1)));
  EXPECT_TRUE(rays.visible(Vec3(0.3, 0, 0), Vec3(0.3, 0, 1)));
  // End points on surfaces do not occlude themselves.
  EXPECT_TRUE(rays.visible(Vec3(0.05, 0.05, 0.5), Vec3(0.4, 0.4, 1.0)));
}

TEST(Embree, StreamVisibilityIsTheSingleRays) {
  // visible_from traces the rays of visible() as one stream, as packets or as single rays: the
  // same answer for each, on the bunny from a wall spot (points on its surface, about half of
  // them hidden, and points in the space around it), the coincident point included; and all
  // visible without geometry.
  auto doc = ConfigDocument::load_string(
      "scene: {objects: [{shape: mesh, mesh: configs/meshes/bunny.obj, position: [0, 0, 0.7],"
      " scale: 0.052}]}",
      "scene.yaml");
  doc->set_base_dir(ELLIPSIS_SOURCE_DIR);
  const Scene s = build_scene(parse_render_config(ConfigNode::root(doc)));
  const EmbreeScene rays(s);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3 from(0.1, -0.05, 0.0);
  std::vector<Vec3> to{from};
  for (int i = 0; i < 3000; ++i) {
    const Triangle t = s.triangle(rng() % s.triangle_count());
    const double a = u(rng), b = u(rng) * (1.0 - a);
    to.push_back(t.p0 + a * (t.p1 - t.p0) + b * (t.p2 - t.p0));
    to.push_back(s.lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(s.hi - s.lo));
  }
  for (const auto mode : {EmbreeScene::Coherence::Coherent, EmbreeScene::Coherence::Incoherent}) {
    std::vector<std::uint8_t> got(to.size());
    rays.visible_from(from, to.data(), to.size(), got.data(), mode);
    std::size_t hidden = 0;
    for (std::size_t i = 0; i < to.size(); ++i) {
      EXPECT_EQ(bool(got[i]), rays.visible(from, to[i])) << i;
      hidden += got[i] == 0;
    }
    EXPECT_GT(hidden, to.size() / 5);
    EXPECT_LT(hidden, to.size() * 4 / 5);
    const EmbreeScene none(Scene{});
    std::vector<std::uint8_t> all(to.size(), 0);
    none.visible_from(from, to.data(), to.size(), all.data(), mode);
    EXPECT_EQ(std::count(all.begin(), all.end(), 1), std::ptrdiff_t(to.size()));
  }
}

}  // namespace
}  // namespace ellipsis
