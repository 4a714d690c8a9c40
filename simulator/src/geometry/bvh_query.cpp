#include "ellipsis/geometry/bvh_query.h"

#include <algorithm>

#include "ellipsis/geometry/closest_point.h"

namespace ellipsis {

PathLengthQuery::PathLengthQuery(const PathLengthBvh& bvh) : m_bvh(&bvh) {
  const Box3 b = bvh.bounds();
  if (!b.empty()) m_scene_extent = (b.hi - b.lo).norm() + b.lo.norm() + b.hi.norm();
  m_stack.reserve(128);
}

void PathLengthQuery::set_foci(const Vec3& f1, const Vec3& f2) {
  m_foci = Foci(f1, f2);
  m_margin = 1e-12 * (m_scene_extent + f1.norm() + f2.norm());
  m_has_foci = true;
}

PathLengthRange PathLengthQuery::node_bounds(uint32_t node) const {
  return path_length_bounds_fast(m_foci.f1, m_foci.f2, m_bvh->nodes()[node].box);
}

bool PathLengthQuery::may_meet(uint32_t slot, double lo, double hi) const {
  if (m_foci.h == 0.0) return true;
  const Triangle& t = m_bvh->slot_triangle(slot);
  const Vec3 &f1 = m_foci.f1, &f2 = m_foci.f2;
  const double v0 = path_length(f1, f2, t.p0), v1 = path_length(f1, f2, t.p1),
               v2 = path_length(f1, f2, t.p2);
  // The maximum is path_length_range's own (the same numbers), so this test is its test.
  if (!(std::max({v0, v1, v2}) >= lo)) return false;
  // The lower bound is lowered by the query's margin, far above the rounding of either side.
  return std::min({v0, v1, v2}) - 2.0 * m_bvh->slot_diameter(slot) - m_margin <= hi;
}

PathLengthRange PathLengthQuery::exact_slot_range(uint32_t slot) const {
  // The confocal sphere (f1 = f2) has a closed-form exact range, ~10x cheaper.
  const Triangle& t = m_bvh->slot_triangle(slot);
  return m_foci.h == 0.0 ? sphere_path_length_range(m_foci.f1, t)
                         : path_length_range(m_foci.f1, m_foci.f2, t, m_bvh->slot_cross(slot));
}

PathLengthRange PathLengthQuery::triangle_range(uint32_t id) const {
  if (m_foci.h == 0.0) return sphere_path_length_range(m_foci.f1, m_bvh->triangle(id));
  return path_length_range(m_foci.f1, m_foci.f2, m_bvh->triangle(id));
}

void PathLengthQuery::query(double tau0, double tau1, std::vector<uint32_t>* out) {
  query(tau0, tau1, out, &m_ranges_out);
  std::sort(out->begin(), out->end());
}

void PathLengthQuery::query(double tau0, double tau1, std::vector<uint32_t>* ids,
                            std::vector<PathLengthRange>* ranges) {
  query(tau0, tau1, ids, ranges, {});
}

void PathLengthQuery::query(double tau0, double tau1, std::vector<uint32_t>* ids,
                            std::vector<PathLengthRange>* ranges,
                            const std::function<bool(uint32_t)>& accept) {
  const std::vector<uint32_t>& order = m_bvh->order();
  if (!accept)
    query_slots(tau0, tau1, ids, ranges, [](uint32_t) { return true; });
  else
    query_slots(tau0, tau1, ids, ranges, [&](uint32_t slot) { return accept(order[slot]); });
  for (uint32_t& s : *ids) s = order[s];  // slots to original ids, in place
}

void brute_force_path_length_query(std::span<const Triangle> triangles, const Vec3& f1,
                                   const Vec3& f2, double tau0, double tau1, double margin,
                                   std::vector<uint32_t>* out) {
  out->clear();
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (path_length_range(f1, f2, triangles[i]).meets(tau0 - margin, tau1 + margin)) {
      out->push_back(static_cast<uint32_t>(i));
    }
  }
}

}  // namespace ellipsis
