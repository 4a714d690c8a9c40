// Closed, consistently oriented components of a scene's objects (scene/closed_solids.h).
#include "ellipsis/scene/closed_solids.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <numeric>
#include <tuple>

namespace ellipsis {

namespace {

// Vertex ids welded by exact position: a mesh file may repeat a vertex for every face around it
// (split normals or texture seams), and tessellated shapes repeat their corners.
std::vector<std::uint32_t> welded_vertices(const std::vector<Vec3>& vertices) {
  std::vector<std::uint32_t> order(vertices.size());
  std::iota(order.begin(), order.end(), 0u);
  const auto key = [&](std::uint32_t v) {
    return std::make_tuple(vertices[v].x(), vertices[v].y(), vertices[v].z());
  };
  // A total order (ties broken by index): the same result on any thread count.
  tbb::parallel_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key(a) < key(b) || (key(a) == key(b) && a < b);
  });
  std::vector<std::uint32_t> weld(vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    weld[order[i]] = i > 0 && key(order[i]) == key(order[i - 1]) ? weld[order[i - 1]] : order[i];
  return weld;
}

struct UnionFind {
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];  // path halving
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<std::uint32_t> parent;
};

// One face's traversal of an edge: the object, the edge's ends (lower id first), whether the face
// runs from the lower to the higher, and the face.
struct EdgeUse {
  std::uint32_t object, lo, hi;
  bool forward;
  std::uint32_t face;
  auto key() const { return std::make_tuple(object, lo, hi); }
};

}  // namespace

std::vector<std::int8_t> closed_solid_sides(const Scene& scene) {
  const std::size_t nf = scene.faces.size();
  const std::vector<std::uint32_t> weld = welded_vertices(scene.vertices);
  std::vector<EdgeUse> uses;
  uses.reserve(3 * nf);
  std::vector<bool> open(nf, false);
  for (std::size_t f = 0; f < nf; ++f) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = weld[scene.faces[f][e]], b = weld[scene.faces[f][(e + 1) % 3]];
      if (a == b) open[f] = true;  // a collapsed edge: not a manifold's face
      uses.push_back({scene.object[f], std::min(a, b), std::max(a, b), a < b, std::uint32_t(f)});
    }
  }
  // A total order again (the face breaks ties).
  tbb::parallel_sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::make_tuple(x.object, x.lo, x.hi, x.forward, x.face) <
           std::make_tuple(y.object, y.lo, y.hi, y.forward, y.face);
  });
  // Each edge: exactly two uses, in opposite directions (sorted: backward first); anything else
  // (a boundary, three faces on an edge, two faces running the same way) opens its faces.
  UnionFind components(nf);
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key() == uses[i].key()) ++j;
    if (j - i == 2 && !uses[i].forward && uses[i + 1].forward) {
      components.join(uses[i].face, uses[i + 1].face);
    } else {
      for (std::size_t u = i; u < j; ++u) open[uses[u].face] = true;
    }
    i = j;
  }
  // Per component: open if any face is, and its enclosed volume (x 6).
  std::vector<bool> component_open(nf, false);
  std::vector<double> volume(nf, 0.0);
  const Vec3 origin = scene.lo;  // near the scene: small terms, little cancellation
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t c = components.find(std::uint32_t(f));
    if (open[f]) component_open[c] = true;
    const Triangle t = scene.triangle(f);
    volume[c] += (t.p0 - origin).dot((t.p1 - origin).cross(t.p2 - origin));
  }
  std::vector<std::int8_t> side(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t c = components.find(std::uint32_t(f));
    if (component_open[c]) continue;
    side[f] = volume[c] > 0.0 ? 1 : (volume[c] < 0.0 ? -1 : 0);
  }
  return side;
}

}  // namespace ellipsis
