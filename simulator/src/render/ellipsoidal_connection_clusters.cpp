// The two-level choice of the ellipsoidal connection (ellipsoidal_connection.h): the cut of the
// BVH into clusters, the clusters' choices per bin, and the clusters' triangles set up when a
// sample first picks one.
#include <algorithm>
#include <cmath>

#include "ellipsis/core/bspline_bump.h"
#include "ellipsis/render/ellipsoidal_connection.h"

namespace ellipsis {

namespace {

// Uniform share of a cluster's modelled path-length density (over its box's range): keeps every
// bin the box reaches choosable whatever the bump model says.
constexpr double kClusterUniformShare = 0.02;
// The rest of the model: the bump (core/bspline_bump.h) mixed with a flat density of the same
// mean and spread (uniform over mean +- sqrt(3) sigma), this much of it. A patch a few
// millimetres across is nearly planar, and a planar patch's area over path length is flat-topped
// with steep sides (a uniform for a strip across the gradient, a trapezoid for a square), where
// the bump is rounded: at the edges of a uniform of its spread its density is a third of the
// uniform's, so a flat cluster's edge bins were picked a third as often as its area there asks. On
// the 940,544-triangle bunny at 4 samples (16x16 scan, the clusters' guide): rel L2 2.71 % with the
// bump alone, 2.49 % with half of each, 2.67 % at 0.8 flat, 3.79 % flat alone; a flat part 0.8x
// or 1.3x as wide, 3.06 % and 3.36 %. (Each cluster's exact share, the sum of its triangles'
// pick weights, would give 1.24 %: the cluster choice is then the one-level choice, at the cost
// of setting up every triangle.)
constexpr double kClusterFlatShare = 0.5;
constexpr double kSqrt3 = 1.7320508075688772;  // sqrt(3): a uniform of spread sigma

// The cluster's modelled distribution of path length (without the box's uniform share).
class ClusterTauModel {
 public:
  ClusterTauModel(double mean, double sigma)
      : m_bump(mean, sigma),
        m_start(mean - kSqrt3 * sigma),
        m_inv_width(sigma > 0.0 ? 0.5 / (kSqrt3 * sigma) : 0.0),
        m_mean(mean) {}
  double cdf(double t) const {
    const double flat = m_inv_width > 0.0 ? std::clamp((t - m_start) * m_inv_width, 0.0, 1.0)
                                          : (t >= m_mean ? 1.0 : 0.0);
    return (1.0 - kClusterFlatShare) * m_bump.cdf(t) + kClusterFlatShare * flat;
  }

 private:
  BSplineBump m_bump;
  double m_start, m_inv_width, m_mean;
};

// The leaf slots [begin, end) under every node (depth first: the first child follows its parent,
// the second is at `offset`).
void node_slots(const PathLengthBvh& bvh, std::uint32_t node, std::vector<std::uint32_t>* begin,
                std::vector<std::uint32_t>* end) {
  const auto& nd = bvh.nodes()[node];
  if (nd.count > 0) {
    (*begin)[node] = nd.offset;
    (*end)[node] = nd.offset + nd.count;
    return;
  }
  node_slots(bvh, node + 1, begin, end);
  node_slots(bvh, nd.offset, begin, end);
  (*begin)[node] = (*begin)[node + 1];
  (*end)[node] = (*end)[nd.offset];
}

// The cone of the cluster's normals (ConnectionMesh::Cluster::normal, cone_cos, cone_sin) and
// their moment (normal_moment).
void normal_cone(const PathLengthBvh& bvh, const std::vector<double>& area,
                 const std::vector<Vec3>& slot_normal, ConnectionMesh::Cluster* c) {
  Vec3 sum = Vec3::Zero();
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  for (std::uint32_t s = c->slot_begin; s < c->slot_end; ++s) {
    const double a = area[bvh.order()[s]];
    sum += a * slot_normal[s];
    moment += a * slot_normal[s] * slot_normal[s].transpose();
  }
  c->normal_moment = moment.cast<float>();
  const double n = sum.norm();
  if (!(n > 1e-12 * c->area)) {  // normals that cancel (a folded cluster): every direction
    c->cone_cos = -1.0;
    c->cone_sin = 0.0;
    return;
  }
  c->normal = sum / n;
  double lowest = 1.0;
  for (std::uint32_t s = c->slot_begin; s < c->slot_end; ++s)
    lowest = std::min(lowest, c->normal.dot(slot_normal[s]));
  c->cone_cos = std::clamp(lowest, -1.0, 1.0);
  c->cone_sin = std::sqrt(1.0 - c->cone_cos * c->cone_cos);
}

}  // namespace

// The highest nodes with at most kClusterTriangles triangles, in leaf order.
std::vector<ConnectionMesh::Cluster> cut_clusters(const PathLengthBvh& bvh,
                                                  const std::vector<double>& area,
                                                  const std::vector<Vec3>& slot_normal) {
  std::vector<ConnectionMesh::Cluster> out;
  if (bvh.nodes().empty()) return out;
  std::vector<std::uint32_t> begin(bvh.nodes().size()), end(bvh.nodes().size());
  node_slots(bvh, 0, &begin, &end);
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    const auto& nd = bvh.nodes()[n];
    if (end[n] - begin[n] > ConnectionMesh::kClusterTriangles && nd.count == 0) {
      stack.push_back(nd.offset);  // second child after the first: leaf order
      stack.push_back(n + 1);
      continue;
    }
    ConnectionMesh::Cluster c;
    c.slot_begin = begin[n];
    c.slot_end = end[n];
    c.box = nd.box;
    double largest = -1.0;
    for (std::uint32_t s = c.slot_begin; s < c.slot_end; ++s) {
      const std::uint32_t id = bvh.order()[s];
      c.area += area[id];
      c.centroid += area[id] * bvh.slot_triangle(s).centroid();
      if (area[id] > largest) {
        largest = area[id];
        c.representative = id;
      }
    }
    if (c.area > 0.0) c.centroid /= c.area;
    // Covariance of the area: each triangle's own, (1/12) sum (p_i - g)(p_i - g)^T about its
    // centroid g, plus its centroid's offset (parallel axes), area-weighted; and the offset-normal
    // moment, sum area (g - centroid) n^T (both 0 for a cluster without area).
    Eigen::Matrix3d spread = Eigen::Matrix3d::Zero(), offset_normal = Eigen::Matrix3d::Zero();
    for (std::uint32_t s = c.slot_begin; s < c.slot_end && c.area > 0.0; ++s) {
      const Triangle& t = bvh.slot_triangle(s);
      const Vec3 g = t.centroid(), d = g - c.centroid;
      Eigen::Matrix3d m = d * d.transpose();
      for (const Vec3& p : {t.p0, t.p1, t.p2}) m += (p - g) * (p - g).transpose() / 12.0;
      spread += area[bvh.order()[s]] / c.area * m;
      offset_normal += area[bvh.order()[s]] * d * slot_normal[s].transpose();
    }
    c.spread = spread.cast<float>();
    c.offset_normal = offset_normal.cast<float>();
    normal_cone(bvh, area, slot_normal, &c);
    out.push_back(c);
  }
  return out;
}

std::size_t EllipsoidalConnection::query_clusters(
    const Vec3& f1, const Vec3& f2, double t0, double dt, int k0, int k1, Culling culling,
    std::function<TriangleImportance(std::uint32_t)> triangle_importance) {
  begin_window(f1, f2, t0, dt, k0, k1);
  m_clustered = true;
  m_culling = culling;
  m_triangle_importance = std::move(triangle_importance);
  m_cluster_ids.clear();
  m_cluster_ranges.clear();
  m_cluster_state.clear();
  m_cluster_tau.clear();
  m_open_bins.clear();
  if (k0 > k1) return 0;
  const double lo = std::max(0.0, t0 + k0 * dt) - m_query.margin();
  const double hi = t0 + (k1 + 1) * dt + m_query.margin();
  const double inv_dt = 1.0 / dt;
  for (std::uint32_t c = 0; c < m_mesh.clusters.size(); ++c) {
    // Culled first (about half of a closed mesh's clusters, whose range is then not needed).
    if (cluster_culled(m_mesh.clusters[c])) continue;
    // The box's range holds every triangle's exact range (conservative bounds), widened by the
    // query's rounding margin as the one-level query's test is.
    PathLengthRange r = path_length_bounds_fast(f1, f2, m_mesh.clusters[c].box);
    r.min -= m_query.margin();
    r.max += m_query.margin();
    if (!r.meets(lo, hi)) continue;
    m_cluster_ids.push_back(c);
    m_cluster_ranges.push_back(r);
    ClusterState st;
    st.k_first = std::max(k0, int(std::floor((r.min - t0) * inv_dt)));
    st.k_last = std::min(k1, int(std::floor((r.max - t0) * inv_dt)));
    m_cluster_state.push_back(st);
    // Path length at the area centroid and its spread over the cluster, to first order:
    // sigma^2 = g^T Spread g with g the path length's gradient there. The mean moves by the
    // cosines' weighting of the area (Cluster::cosine_weighted_offset: a cluster across a crease
    // holds a face turned to the foci beside one at a grazing angle), held within the flat
    // part's half-width (sqrt(3) sigma). On the 940,544-triangle bunny at 4 samples (16x16
    // scan, seeds 1-6): rel L2 2.48 % -> 2.28 %; the exact mean of its triangles weighted by
    // their importances (culled ones left out) gave 2.30 % (seeds 1-4), with the culled ones
    // 2.33 %.
    const ConnectionMesh::Cluster& cl = m_mesh.clusters[c];
    const Vec3 d1 = cl.centroid - f1, d2 = cl.centroid - f2;
    const double n1 = d1.norm(), n2 = d2.norm();
    const Vec3 u1 = n1 > 0.0 ? Vec3(d1 / n1) : Vec3::Zero();
    const Vec3 u2 = n2 > 0.0 ? Vec3(d2 / n2) : Vec3::Zero();
    const Vec3 grad = u1 + u2;
    const double sigma = std::sqrt(std::max(0.0, grad.dot(cl.spread.cast<double>() * grad)));
    const double offset =
        std::clamp(cl.cosine_weighted_offset(grad, u1, u2), -kSqrt3 * sigma, kSqrt3 * sigma);
    m_cluster_tau.push_back({n1 + n2 + offset, sigma});
  }
  m_cluster_importance.assign(m_cluster_ids.size(), 0.0);
  m_cluster_inv_share.assign(m_cluster_ids.size(), 1.0);
  return m_cluster_ids.size();
}

// Culling::BackFaces for a whole cluster of a solid's faces: skipped when a focus f is behind
// every one of its triangles' planes, which holds when, with a the cone's outward axis and theta
// its half-angle (< 90 degrees), a . (f - p) < -sin(theta) |f - p| for every point p of its box:
// then the angle between a and f - p exceeds 90 degrees + theta, so every normal within theta
// of a has n . (f - p) < 0, at every vertex. Tested with the largest a . (f - p) and the largest
// |f - p| over the box (sufficient). Only clusters all of whose triangles culled() would skip.
bool EllipsoidalConnection::cluster_culled(const ConnectionMesh::Cluster& cl) const {
  if (m_culling != Culling::BackFaces || cl.side == 0 || !(cl.cone_cos > 0.0)) return false;
  const Vec3 a = double(cl.side) * cl.normal;
  const auto behind = [&](const Vec3& f) {
    double top = a.dot(f), far2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      top -= std::min(a[i] * cl.box.lo[i], a[i] * cl.box.hi[i]);
      far2 += std::max((f[i] - cl.box.lo[i]) * (f[i] - cl.box.lo[i]),
                       (f[i] - cl.box.hi[i]) * (f[i] - cl.box.hi[i]));
    }
    return top < -cl.cone_sin * std::sqrt(far2);
  };
  return behind(m_foci.f1) || (!(m_foci.f1 == m_foci.f2) && behind(m_foci.f2));
}

void EllipsoidalConnection::set_cluster_importance(std::size_t i, double importance,
                                                   double visible_share) {
  m_cluster_importance[i] = importance;
  m_cluster_inv_share[i] = visible_share > 0.0 ? 1.0 / visible_share : 1.0;
}

// The bins' cluster choices: weight = importance x the share of the cluster's (conservative)
// range inside the bin, so every cluster that can hold area in a bin has a positive weight.
void EllipsoidalConnection::build_cluster_choices() {
  const int nb = m_k1 - m_k0 + 1;
  const std::size_t nc = m_cluster_ids.size();
  for (std::size_t i = 0; i < nc; ++i)
    if (m_cluster_importance[i] > 0.0)
      add_span(m_cluster_state[i].k_first, m_cluster_state[i].k_last, m_k0, m_k1,
               m_bin_cands.data());
  close_spans(m_bin_cands.data(), nb, 0);
  m_cands.resize(m_bin_cands[nb]);
  m_fill.assign(m_bin_cands.begin(), m_bin_cands.end() - 1);
  for (std::size_t i = 0; i < nc; ++i) {
    if (!(m_cluster_importance[i] > 0.0)) continue;
    const PathLengthRange& r = m_cluster_ranges[i];
    const double inv_span = 1.0 / std::max(r.max - r.min, 1e-300);
    const ClusterTauModel model(m_cluster_tau[i][0], m_cluster_tau[i][1]);
    double cdf_lo = -1.0;  // the CDF at the current bin's lower end, carried across bins
    for (int k = m_cluster_state[i].k_first; k <= m_cluster_state[i].k_last; ++k) {
      const double tau0 = std::max(0.0, m_t0 + k * m_dt), tau1 = m_t0 + (k + 1) * m_dt;
      const double lo = std::max(tau0, r.min), hi = std::min(tau1, r.max);
      const double len = std::max(0.0, hi - lo);
      // The share of its area in the bin: a normal-like bump (core/bspline_bump.h) and a flat
      // density around the centroid's path length with its first-order spread
      // (kClusterFlatShare), mixed with a uniform density over the box's range (positive
      // wherever the box reaches). A bin's lower end is the previous one's upper end (the same
      // expression), so its CDF is carried.
      const double c_lo = cdf_lo >= 0.0 ? cdf_lo : model.cdf(lo), c_hi = model.cdf(hi);
      cdf_lo = c_hi;
      const double share =
          (kClusterUniformShare * len * inv_span + (1.0 - kClusterUniformShare) * (c_hi - c_lo)) *
          small_patch_falloff(m_cluster_tau[i][0], 0.5 * (lo + hi));
      const double w = len > 0.0 ? m_cluster_importance[i] * share : 0.0;
      m_bin_weight[std::size_t(k - m_k0)] += w;
      m_cands[m_fill[std::size_t(k - m_k0)]++] = {std::uint32_t(i), -1,
                                                  m_bin_weight[std::size_t(k - m_k0)]};
      m_bin_weight_all[std::size_t(k - m_k0)] += w * m_cluster_inv_share[i];
    }
  }
}

// Cluster c's triangles that can reach the window, with the caller's importance and their tau
// models, and their choices in each of the cluster's bins.
void EllipsoidalConnection::open_cluster(std::size_t c) {
  const ConnectionMesh::Cluster& cl = m_mesh.clusters[m_cluster_ids[c]];
  const double lo = std::max(0.0, m_t0 + m_k0 * m_dt) - m_query.margin();
  const double hi = m_t0 + (m_k1 + 1) * m_dt + m_query.margin();
  const std::uint32_t first = std::uint32_t(m_slots.size());
  for (std::uint32_t slot = cl.slot_begin; slot < cl.slot_end; ++slot) {
    if (culled(slot)) continue;
    const PathLengthRange r = m_query.exact_slot_range(slot);
    if (!r.meets(lo, hi)) continue;
    add_triangle(slot, r);
  }
  ClusterState& st = m_cluster_state[c];
  const int nb = st.k_last - st.k_first + 1;
  st.bins = std::int32_t(m_open_bins.size());
  m_open_bins.resize(m_open_bins.size() + std::size_t(nb) + 1);
  m_scratch_weight.resize(std::size_t(2 * nb));
  build_bins(first, std::uint32_t(m_slots.size()), st.k_first, st.k_last, &m_open_bins[st.bins],
             m_scratch_weight.data(), m_scratch_weight.data() + nb);
}

void EllipsoidalConnection::add_triangle(std::uint32_t slot, const PathLengthRange& range) {
  m_slots.push_back(slot);
  m_ranges.push_back(range);
  TriangleState ts;
  const double inv_dt = 1.0 / m_dt;
  ts.k_first = std::max(m_k0, int(std::floor((range.min - m_t0) * inv_dt)));
  ts.k_last = std::min(m_k1, int(std::floor((range.max - m_t0) * inv_dt)));
  m_tri.push_back(ts);
  const TriangleImportance imp = m_triangle_importance(slot);
  set_triangle_importance(m_slots.size() - 1, imp.importance, imp.fine_model, imp.visible_share);
}

bool EllipsoidalConnection::sample_clustered(int k, double u, double u_arc, ConnectionSample* out) {
  const std::uint32_t c0 = bin_begin(k), c1 = bin_end(k);
  if (c0 == c1) return false;
  double total = 0.0;
  const double t = pick_target(c1, u, &total);
  const std::uint32_t j = pick(c0, c1, t);
  // Copies: opening the cluster appends to m_cands.
  const double c_lo = j > c0 ? m_cands[j - 1].cdf : 0.0, w = m_cands[j].cdf - c_lo;
  const std::size_t c = m_cands[j].index;
  if (!(w > 0.0)) return false;
  if (m_cluster_state[c].bins < 0) open_cluster(c);
  const ClusterState& st = m_cluster_state[c];
  if (k < st.k_first || k > st.k_last) return false;
  const std::size_t at = std::size_t(st.bins) + std::size_t(k - st.k_first);
  // The number that picked the cluster, stretched over the cluster's own choice.
  const double v = std::clamp((t - c_lo) / w, 0.0, std::nextafter(1.0, 0.0));
  return sample_triangle(m_open_bins[at], m_open_bins[at + 1], k, v, u_arc, w / total, out);
}

}  // namespace ellipsis
