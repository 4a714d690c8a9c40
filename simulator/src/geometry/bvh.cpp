#include "ellipsis/geometry/bvh.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace ellipsis {

namespace {

constexpr int kBins = 16;
constexpr uint32_t kLeafMax = 4;

}  // namespace

PathLengthBvh::PathLengthBvh(std::span<const Triangle> triangles)
    : m_triangles(triangles.begin(), triangles.end()) {
  const auto n = static_cast<uint32_t>(m_triangles.size());
  m_order.resize(n);
  std::iota(m_order.begin(), m_order.end(), 0u);
  if (n == 0) return;
  std::vector<Box3> boxes(n);
  std::vector<Vec3> centroids(n);
  for (uint32_t i = 0; i < n; ++i) {
    boxes[i] = Box3::of(m_triangles[i]);
    centroids[i] = boxes[i].centre();
  }
  m_nodes.reserve(2 * (n / kLeafMax + 1));
  build(0, n, 1, boxes, centroids);
  m_slot_triangles.resize(n);
  m_slot_cross.resize(n);
  m_slot_diameter.resize(n);
  for (uint32_t s = 0; s < n; ++s) {
    m_slot_triangles[s] = m_triangles[m_order[s]];
    m_slot_cross[s] = m_slot_triangles[s].accurate_cross();
    m_slot_diameter[s] = m_slot_triangles[s].diameter();
  }
}

PathLengthBvh PathLengthBvh::from_mesh(const std::vector<Vec3>& vertices,
                                       const std::vector<std::array<uint32_t, 3>>& indices) {
  std::vector<Triangle> tris;
  tris.reserve(indices.size());
  for (const auto& idx : indices) {
    if (idx[0] < vertices.size() && idx[1] < vertices.size() && idx[2] < vertices.size()) {
      tris.push_back({vertices[idx[0]], vertices[idx[1]], vertices[idx[2]]});
    } else {
      const Vec3 z = Vec3::Zero();
      tris.push_back({z, z, z});  // degenerate: never yields a section
    }
  }
  return PathLengthBvh(tris);
}

// Builds the subtree over m_order[begin, end) and returns its node index. Binned SAH (Wald 2007)
// on the centroid bounds' longest axis; falls back to a median split when SAH finds no split.
uint32_t PathLengthBvh::build(uint32_t begin, uint32_t end, int depth, std::vector<Box3>& boxes,
                              std::vector<Vec3>& centroids) {
  m_depth = std::max(m_depth, depth);
  const auto index = static_cast<uint32_t>(m_nodes.size());
  m_nodes.emplace_back();
  Box3 box, cbox;
  for (uint32_t i = begin; i < end; ++i) {
    box.extend(boxes[m_order[i]]);
    cbox.extend(centroids[m_order[i]]);
  }
  m_nodes[index].box = box;
  const uint32_t count = end - begin;
  auto make_leaf = [&] {
    m_nodes[index].offset = begin;
    m_nodes[index].count = count;
    return index;
  };
  if (count <= kLeafMax) return make_leaf();

  const Vec3 ext = cbox.hi - cbox.lo;
  int axis = 0;
  if (ext.y() > ext[axis]) axis = 1;
  if (ext.z() > ext[axis]) axis = 2;
  uint32_t mid = begin + count / 2;
  if (ext[axis] > 0.0) {
    Box3 bin_box[kBins];
    uint32_t bin_count[kBins] = {};
    const double scale = kBins / ext[axis];
    auto bin_of = [&](uint32_t id) {
      const int b = static_cast<int>((centroids[id][axis] - cbox.lo[axis]) * scale);
      return std::clamp(b, 0, kBins - 1);
    };
    for (uint32_t i = begin; i < end; ++i) {
      const int b = bin_of(m_order[i]);
      ++bin_count[b];
      bin_box[b].extend(boxes[m_order[i]]);
    }
    double right_area[kBins];
    uint32_t right_count[kBins];
    Box3 acc;
    uint32_t cnt = 0;
    for (int b = kBins - 1; b > 0; --b) {
      acc.extend(bin_box[b]);
      cnt += bin_count[b];
      right_area[b] = acc.half_area();
      right_count[b] = cnt;
    }
    double best = std::numeric_limits<double>::infinity();
    int best_split = -1;
    acc = Box3{};
    cnt = 0;
    for (int b = 1; b < kBins; ++b) {
      acc.extend(bin_box[b - 1]);
      cnt += bin_count[b - 1];
      if (cnt == 0 || right_count[b] == 0) continue;
      const double cost = acc.half_area() * cnt + right_area[b] * right_count[b];
      if (cost < best) {
        best = cost;
        best_split = b;
      }
    }
    if (best_split > 0) {
      const auto it = std::partition(m_order.begin() + begin, m_order.begin() + end,
                                     [&](uint32_t id) { return bin_of(id) < best_split; });
      mid = static_cast<uint32_t>(it - m_order.begin());
    }
  }
  if (mid == begin || mid == end) {
    // All centroids coincide along every axis (or SAH found nothing): median by index keeps the
    // tree balanced; the boxes still bound their triangles exactly.
    mid = begin + count / 2;
    std::nth_element(m_order.begin() + begin, m_order.begin() + mid, m_order.begin() + end,
                     [&](uint32_t x, uint32_t y) {
                       return centroids[x][axis] < centroids[y][axis] ||
                              (centroids[x][axis] == centroids[y][axis] && x < y);
                     });
  }
  build(begin, mid, depth + 1, boxes, centroids);
  const uint32_t right = build(mid, end, depth + 1, boxes, centroids);
  m_nodes[index].offset = right;
  m_nodes[index].count = 0;
  return index;
}

}  // namespace ellipsis
