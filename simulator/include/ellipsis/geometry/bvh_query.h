// "Every triangle whose path-length range for (f1, f2) meets [tau0, tau1]".
//
// A PathLengthQuery is bound to one BVH and one foci pair at a time. It keeps no per-foci cache:
// a scan point queries its whole window once, so every node and triangle is tested once, and
// caching their ranges only wrote ~20 bytes per triangle per scan point into memory that the
// setup's own data then pushed out of cache (the bunny at 32 x 32, 4 samples, one thread:
// 14.1 -> 12.6 M misses of a 1 MB cache over the whole run, cachegrind). After the first use it
// allocates nothing as long as the output vector keeps its capacity. Not thread-safe: use one
// query object per thread (the BVH itself is shared, read-only).
//
// Node test: the cheap box bounds [dist(f1,B) + dist(f2,B), far(f1,B) + far(f2,B)] (exact for
// the confocal sphere, conservative otherwise); leaf test: the exact triangle range. Both are
// widened by a relative margin of 1e-12 of the scene scale, so rounding never loses a triangle.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "ellipsis/geometry/bvh.h"
#include "ellipsis/geometry/path_length.h"
#include "ellipsis/geometry/spheroid.h"

namespace ellipsis {

class PathLengthQuery {
 public:
  explicit PathLengthQuery(const PathLengthBvh& bvh);

  void set_foci(const Vec3& f1, const Vec3& f2);
  const Foci& foci() const { return m_foci; }
  // The margin used for the current foci: 1e-12 * (scene extent + |f1| + |f2|).
  double margin() const { return m_margin; }

  // Replaces *out with the original ids (ascending) of the triangles whose exact range meets
  // [tau0 - margin, tau1 + margin].
  void query(double tau0, double tau1, std::vector<uint32_t>* out);
  // The same set, in BVH leaf order instead (deterministic, and spatially coherent, which is
  // what a stratified pick over the list wants), with each triangle's exact range beside it.
  void query(double tau0, double tau1, std::vector<uint32_t>* ids,
             std::vector<PathLengthRange>* ranges);
  // The same, restricted to the triangles `accept(original id)` keeps, tested before the
  // exact range is computed (a caller that knows a triangle cannot matter saves its range).
  void query(double tau0, double tau1, std::vector<uint32_t>* ids,
             std::vector<PathLengthRange>* ranges, const std::function<bool(uint32_t)>& accept);
  // The same in leaf slots: *slots (ascending) instead of ids, filtered by `accept_slot(slot)`
  // (inlined: the hot path of the ellipsoidal estimator, whose per-triangle data lie in leaf
  // order, so that a scan point's reads run through memory in order). When the window holds the
  // root's whole range every node meets it: the leaves are then scanned in order without node
  // tests (the depth-first order visits them in that order too, so the output is the same).
  template <class AcceptSlot>
  void query_slots(double tau0, double tau1, std::vector<uint32_t>* slots,
                   std::vector<PathLengthRange>* ranges, AcceptSlot&& accept_slot);
  // Exact range of triangle `id` (original id) for the current foci.
  PathLengthRange triangle_range(uint32_t id) const;
  // The same for the triangle in leaf slot `slot` (the query's own test, bit for bit).
  PathLengthRange exact_slot_range(uint32_t slot) const;

 private:
  PathLengthRange node_bounds(uint32_t node) const;
  // False only where the exact range of the triangle in `slot` cannot meet [lo, hi]: on a
  // spheroid, its exact maximum (the vertices' largest L) below
  // lo, or a lower bound of its minimum (the vertices' smallest L less twice the triangle's
  // diameter: L is 2-Lipschitz, and every point of a triangle lies within its diameter of each
  // vertex) above hi. About a third of the exact range's cost, which a narrow window (the
  // single bins of the longer paths' densities) then saves for most triangles; the triangles
  // kept are the same.
  bool may_meet(uint32_t slot, double lo, double hi) const;

  const PathLengthBvh* m_bvh;
  Foci m_foci;
  double m_margin = 0.0;
  double m_scene_extent = 0.0;
  bool m_has_foci = false;
  std::vector<uint32_t> m_stack;
  std::vector<PathLengthRange> m_ranges_out;  // scratch for the sorted query
};

template <class AcceptSlot>
void PathLengthQuery::query_slots(double tau0, double tau1, std::vector<uint32_t>* slots,
                                  std::vector<PathLengthRange>* ranges, AcceptSlot&& accept_slot) {
  slots->clear();
  ranges->clear();
  const auto& nodes = m_bvh->nodes();
  if (nodes.empty() || !m_has_foci) return;
  const double lo = tau0 - m_margin, hi = tau1 + m_margin;
  // `narrow`: the window is narrower than the root's bounds, so a triangle's vertices may
  // already show that it misses the window (may_meet).
  const auto visit_leaf_slots = [&](uint32_t begin, uint32_t end, bool narrow) {
    for (uint32_t s = begin; s < end; ++s) {
      if (!accept_slot(s)) continue;
      if (narrow && !may_meet(s, lo, hi)) continue;
      const PathLengthRange r = exact_slot_range(s);
      if (!r.meets(lo, hi)) continue;
      slots->push_back(s);
      ranges->push_back(r);
    }
  };
  const PathLengthRange root = node_bounds(0);
  if (root.min >= lo && root.max <= hi) {
    visit_leaf_slots(0, uint32_t(m_bvh->size()), false);
    return;
  }
  m_stack.clear();
  m_stack.push_back(0);
  while (!m_stack.empty()) {
    const uint32_t ni = m_stack.back();
    m_stack.pop_back();
    if (!node_bounds(ni).meets(lo, hi)) continue;
    const auto& node = nodes[ni];
    if (node.count == 0) {
      m_stack.push_back(node.offset);
      m_stack.push_back(ni + 1);
      continue;
    }
    visit_leaf_slots(node.offset, node.offset + node.count, true);
  }
}

// The brute-force twin: the same predicate evaluated on every triangle.
void brute_force_path_length_query(std::span<const Triangle> triangles, const Vec3& f1,
                                   const Vec3& f2, double tau0, double tau1, double margin,
                                   std::vector<uint32_t>* out);

}  // namespace ellipsis
