#include "ellipsis/scene/shape_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ellipsis/scene/glyph.h"
#include "ellipsis/scene/mesh_loader.h"
#include "ellipsis/scene/shapes.h"

namespace ellipsis {
namespace {

constexpr double kHugeSize = 1e6;  // metres: bound on any size, to reject typos like 1e30

std::array<double, 3> flat_box(const ObjectConfig& o) { return {o.size[0], o.size[1], 0.0}; }
std::array<double, 3> disk_box(const ObjectConfig& o) { return {2 * o.size[0], 2 * o.size[0], 0.0}; }
std::array<double, 3> solid_box(const ObjectConfig& o) { return {o.size[0], o.size[1], o.size[2]}; }
std::array<double, 3> ball_box(const ObjectConfig& o) {
  return {2 * o.size[0], 2 * o.size[0], 2 * o.size[0]};
}
std::array<double, 3> mesh_box(const ObjectConfig& o) {
  const auto b = load_mesh(o.mesh, o.where).bounds();
  return {b[1].x() - b[0].x(), b[1].y() - b[0].y(), b[1].z() - b[0].z()};
}

TriangleMesh quad_triangles(const ObjectConfig& o) { return make_quad(o.size[0], o.size[1]); }
TriangleMesh disk_triangles(const ObjectConfig& o) { return make_disk(o.size[0], o.tessellation); }
TriangleMesh box_triangles(const ObjectConfig& o) {
  return make_box(o.size[0], o.size[1], o.size[2]);
}
TriangleMesh sphere_triangles(const ObjectConfig& o) {
  return make_sphere(o.size[0], o.tessellation);
}
TriangleMesh glyph_triangles(const ObjectConfig& o) {
  return make_glyph(o.text.at(0), o.size[0], o.size[1], o.size[2]);
}
// A mesh's `tessellation` is midpoint subdivision (triangle_mesh.h), refused above this many
// triangles: the renderer keeps a few hundred bytes per triangle (its BVHs, Embree's, the
// visibility guide), and the growth is 4x per level.
constexpr std::size_t kMaxSubdividedTriangles = std::size_t(1) << 22;

// Meshes are centred on the centre of their bounding box (scene.h).
TriangleMesh mesh_triangles(const ObjectConfig& o) {
  TriangleMesh m = load_mesh(o.mesh, o.where);
  if (o.tessellation > 0) {
    const std::size_t count = m.faces.size() << (2 * o.tessellation);
    if (m.faces.size() > (kMaxSubdividedTriangles >> (2 * o.tessellation)))
      throw InputError(o.where, fmt::format("{}: tessellation {} makes {} triangles of its {}; at "
                                            "most {} (lower tessellation)",
                                            o.mesh.string(), o.tessellation, count, m.faces.size(),
                                            kMaxSubdividedTriangles));
    m = subdivide_midpoints(m, o.tessellation);
  }
  const auto b = m.bounds();
  const Vec3 centre = 0.5 * (b[0] + b[1]);
  for (Vec3& v : m.vertices) v -= centre;
  return m;
}

// Disk: rim segments (at least 8 for a recognisable circle); sphere: subdivision level of an
// icosahedron (4 = 5120 triangles; 7 = 327680, beyond which the triangle count explodes); mesh:
// midpoint subdivision levels (0: the file's triangles; 5: 1024x them).
constexpr TessellationRange kDiskSegments{64, 8, 1 << 16};
constexpr TessellationRange kSphereLevels{4, 0, 7};
constexpr TessellationRange kMeshLevels{0, 0, 5};

// Defaults: render sizes in metres; library proportions (a glyph's 5 x 7 cells, 1 deep).
const ShapeType kShapes[] = {
    {ShapeKind::Quad, "quad", 2, {0.5, 0.5}, {1, 1}, {}, flat_box, quad_triangles},
    {ShapeKind::Disk, "disk", 1, {0.25}, {0.5}, kDiskSegments, disk_box, disk_triangles},
    {ShapeKind::Box, "box", 3, {0.3, 0.3, 0.3}, {1, 1, 1}, {}, solid_box, box_triangles},
    {ShapeKind::Sphere, "sphere", 1, {0.2}, {0.5}, kSphereLevels, ball_box, sphere_triangles},
    {ShapeKind::Glyph, "glyph", 3, {0.25, 0.35, 0.05}, {5, 7, 1}, {}, solid_box, glyph_triangles},
    {ShapeKind::Mesh, "mesh", 0, {}, {}, kMeshLevels, mesh_box, mesh_triangles},
};

constexpr std::string_view kNames[] = {"quad", "disk", "box", "sphere", "glyph", "mesh"};
static_assert(std::size(kNames) == std::size(kShapes));

}  // namespace

std::span<const ShapeType> shape_types() { return kShapes; }

const ShapeType& shape_type(ShapeKind kind) {
  for (const ShapeType& t : kShapes)
    if (t.kind == kind) return t;
  throw std::logic_error("shape kind missing from the shape table");
}

std::span<const std::string_view> shape_names() { return kNames; }

ShapeKind shape_kind(std::string_view name) {
  for (const ShapeType& t : kShapes)
    if (t.name == name) return t.kind;
  throw std::logic_error(fmt::format("'{}' is not in the shape table", name));
}

void parse_shape_size(const ConfigNode& n, SizeDefaults defaults, std::string_view mesh_size_error,
                      ObjectConfig& o) {
  const ShapeType& t = shape_type(o.shape);
  const auto& d = defaults == SizeDefaults::Render ? t.render_size : t.library_size;
  o.size.assign(d.begin(), d.begin() + std::ptrdiff_t(t.size_count));
  const ConfigNode size = n.child("size");
  if (!size.defined()) return;
  const std::size_t want = t.size_count;
  if (want == 0) size.fail(std::string(mesh_size_error));
  o.size = size.as_doubles();
  if (o.size.size() != want)
    size.fail(fmt::format("a {} takes {} size value{}", t.name, want, want > 1 ? "s" : ""));
  for (double s : o.size)
    if (!(s > 0.0 && s < kHugeSize)) size.fail(fmt::format("sizes must be in (0, {}) m", kHugeSize));
}

void parse_tessellation(const ConfigNode& n, ObjectConfig& o) {
  const TessellationRange& r = shape_type(o.shape).tessellation;
  if (r.hi > 0)
    o.tessellation = int(n.get_int("tessellation", r.fallback, r.lo, r.hi));
  else if (n.has("tessellation"))
    n.child("tessellation").fail("only disks, spheres and meshes take 'tessellation'");
}

void require_shape_keys(const ConfigNode& n, const ObjectConfig& o) {
  if (o.shape == ShapeKind::Mesh) {
    if (!n.has("mesh")) n.fail("shape 'mesh' needs a 'mesh' file (OBJ or PLY)");
  } else if (n.has("mesh")) {
    n.child("mesh").fail("'mesh' is only valid with shape: mesh");
  }
  if (o.shape != ShapeKind::Glyph && n.has("text"))
    n.child("text").fail("'text' is only valid with shape: glyph");
}

double bounding_radius(const ObjectConfig& o, const std::array<double, 3>& box) {
  if (o.shape == ShapeKind::Disk || o.shape == ShapeKind::Sphere) return o.scale * o.size[0];
  // Everything else is centred on its bounding box, so the half diagonal bounds it.
  return 0.5 * o.scale * std::sqrt(box[0] * box[0] + box[1] * box[1] + box[2] * box[2]);
}

}  // namespace ellipsis
