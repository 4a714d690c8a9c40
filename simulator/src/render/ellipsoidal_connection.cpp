// The ellipsoidal connection (ellipsoidal_connection.h): culling query, tau model, candidate
// pick and the point on the section.
#include "ellipsis/render/ellipsoidal_connection.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ellipsis/core/vector_clones.h"
#include "ellipsis/geometry/arc_sampling.h"
#include "ellipsis/geometry/closest_point.h"

namespace ellipsis {

namespace {

// Floor of a candidate's area share by its tau-overlap share: keeps p_j > 0 where the area
// model says a triangle has no area in a bin it does reach. For the exact-area weights (large
// triangles) 0.05; 0.01 there made the occlusion scene's seed-pair error 4.0 % -> 5.2 % at 4
// samples. The tent (with its shifted peak, kTentPeakShift) needs less: on the bunny at 8 samples
// 0.98 / 0.88 / 0.85 / 0.85 % at 0.05 / 0.02 / 0.01 / 0 (3 seeds against the reference).
constexpr double kOverlapFloor = 0.05, kTentOverlapFloor = 0.01;

// The tent's blind spot: below its lowest vertex value g0 (where the exact range starts when
// the closest point is inside the triangle or on an edge) the tent has no mass, but the area
// density there is about the triangle's mean, 1 / span (a smooth minimum). The part of a bin's
// overlap below g0 therefore counts at the uniform share, and the bin's tau density is that
// much uniform. Without it such a bin's few picks carried 20x their weight (a bunny bin at
// 21x its neighbours, seed-pair rel L2 12 % instead of 2.4 %).
double gap_share(double lo, double hi, double g0, double inv_span) {
  return std::max(0.0, std::min(hi, g0) - lo) * inv_span;
}
// The tent fits when the path length is nearly linear over the triangle: the triangle is
// small against its distance to both foci (the model's error is second order in that ratio)...
constexpr double kTentSmall = 0.1;
// ... and its minimum is (near) a vertex: the range starts within this share of the tent's
// width below the smallest vertex value.
constexpr double kTentMinGap = 0.1;
// The path length lies below the tent's plane inside the triangle (it is convex), by a quadratic
// that vanishes at the vertices: its extremes, at vertices, are the tent's g0 and g2, and its
// mean is the tent's lowered by a third of the edges' midpoint deficits (the midpoint rule is
// exact for quadratics). The tent keeps g0 and g2 and moves its peak g1 down by this share of
// the deficits' sum (1 would make its mean exact): on the bunny (8 samples, 3 seeds against the
// reference) rel L2 1.12 % unshifted, 1.02 / 1.00 / 0.98 / 0.98 / 0.99 / 1.04 / 1.47 % at 0.3 /
// 0.4 / 0.5 / 0.6 / 0.7 / 1 / 2; at 1 sample 5.47 % -> 4.45 % (0.5). (The L2-best plane through
// the quadratic, every vertex moved: 1.05 % at half, 1.10 % whole. Exact area shares from
// area_below instead of the tent's: 1.02 % in 2.3x the time.)
constexpr double kTentPeakShift = 0.5;
// The pick weights take a tent triangle's area share in a bin from the bubble instead
// (render/bulge_cdf.h): the interpolant's tent CDF plus, to first order in the deficits, the area
// the bubble brings below each level. On a 2 x 2 bunny scan the exact share over it lies within
// 0.9977-1.018 for 98 % of the (triangle, bin) pairs, 0.919-1.087 over the shifted tent's. Where
// the first order is not trusted (BulgeCdf::kTrust: near-level edges, where a bin's share can come
// out at or near 0 while the exact one is 10^5 x that), this share of the shifted tent's mass is
// the floor. 32 x 32 bunny at 6 samples (4 seeds against a 512-sample reference): rel L2 0.856 %
// with the shifted tent, with the bubble 0.807 / 0.800 / 0.796 / 0.823 % at a floor of 0.1 / 0.25
// / 0.5 / 1 (in every bin), 0.796 % with the floor only in the untrusted triangles (at kTrust 0.25
// and 0.5 alike), 0.794 % with area_below's exact shares (0.920 % without a floor, 1.022 % with
// the unshifted tent alone).
constexpr double kBulgeTentFloor = 0.5;
// Uniform share of the tau density: 2 x the relative deficit of the tent (tuned on the bunny;
// any value in (0, 1] keeps the estimate unbiased), between 2 % and 1. It was 4 before the
// tent's peak was lowered (kTentPeakShift); with the lowered peak, on the bunny at 8 samples
// (3 seeds against the reference, kRateBeta moved with it so that the same triangles take the
// measured rates): gain 4 0.85 % in 1.85 s, 2 0.81 % in 1.83 s, 1 and 1.5 0.81 %.
constexpr double kBetaGain = 2.0, kBetaMin = 0.02;
// Above this uniform share, or without a tent (the minimum inside the triangle or on an edge,
// well below its lowest vertex), the tent fits so badly that tau comes from the measured-rate
// model (ellipsoidal_connection_rates.cpp): on the bunny these are the triangles facing the
// wall, whose area crowds near the start of their range, and their samples at 2-5x their bin's
// value made most of a 1-sample render's error. At equal time 0.07-0.15 were about as good
// with kBetaGain 4, 0.04 and 0 (every triangle) spend more on the model's nodes than they save
// (docs/bench.md); 0.05 with kBetaGain 2 is the same threshold on the tent's relative deficit
// (2.5 %). (With gain 2: 0.07 0.84 % in 1.78 s, 0.06 0.83 % in 1.80 s, 0.04 0.80 % in 1.89 s.)
constexpr double kRateBeta = 0.05;
// A tent's piece below (above) its middle vertex is nearly level where the deficit of the edge
// between its lowest (highest) vertices is above this share of the piece's rise g1 - g0 (g2 -
// g1): kRateBeta judges the deficits against the whole width, but the tent's density on a
// narrow piece is off by the deficit against that piece (the edge dips below the level the
// tent gives its vertices). Its bins over that piece take the measured rates: on the 32x32
// bench scene (8 seeds) 4 samples 0.954 -> 0.915 % for +3.1 % instructions, 1 sample 2.433 ->
// 2.306 % for +1.1 %; 0.05: 0.912 % for ~0.4 % more; 0.2: 0.936 %; the whole triangle on the
// measured rates at 0.1: 0.912 % for +10 % (docs/bench.md, "2026-12-25 (evening)").
constexpr double kNearLevelDeficit = 0.1;

double distance_to(const Vec3& f, const Triangle& t) {
  return (closest_point_on_triangle(f, t) - f).norm();
}

// How far |x - f| is below its chord along an edge of length^2 l2 whose ends are at distances
// ra, rb from f, at the midpoint: with r_m that distance, the parallelogram law gives
// ((ra + rb)/2)^2 - r_m^2 = (l2 - (ra - rb)^2) / 4, so the deficit (ra + rb)/2 - r_m is about
// (l2 - (ra - rb)^2) / (4 (ra + rb)) (r_m ~ (ra + rb)/2). The path length's deficit is the sum
// over both foci (a convex function lies below its chords).
double distance_deficit(double l2, double ra, double rb) {
  const double dr = ra - rb;
  return ra + rb > 0.0 ? std::max(0.0, l2 - dr * dr) / (4.0 * (ra + rb)) : 0.0;
}

}  // namespace

ConnectionMesh::ConnectionMesh(const PathLengthBvh& b, const std::vector<std::int8_t>& solid_side)
    : bvh(b) {
  const std::size_t n = bvh.size();
  area.reserve(n);
  diameter.reserve(n);
  for (std::size_t f = 0; f < n; ++f) {
    const Triangle& t = bvh.triangle(std::uint32_t(f));
    area.push_back(t.area());
    diameter.push_back(t.diameter());
  }
  slot_normal.reserve(n);
  slot_area.reserve(n);
  slot_diameter.reserve(n);
  slot_edge_length2.reserve(n);
  for (std::size_t s = 0; s < n; ++s) {
    const Triangle& t = bvh.slot_triangle(std::uint32_t(s));
    slot_normal.push_back(t.normal());
    slot_area.push_back(area[bvh.order()[s]]);
    slot_diameter.push_back(diameter[bvh.order()[s]]);
    slot_edge_length2.push_back(
        {(t.p1 - t.p0).squaredNorm(), (t.p2 - t.p1).squaredNorm(), (t.p0 - t.p2).squaredNorm()});
  }
  if (n <= kSphereFrameTriangles) {
    slot_sphere_frame.reserve(n);
    for (std::size_t s = 0; s < n; ++s)
      slot_sphere_frame.push_back(sphere_section_frame(bvh.slot_triangle(std::uint32_t(s))));
  }
  slot_side.assign(n, 0);
  if (!solid_side.empty())
    for (std::size_t s = 0; s < n; ++s) slot_side[s] = solid_side.at(bvh.order()[s]);
  clusters = cut_clusters(bvh, area, slot_normal);
  for (Cluster& c : clusters) {
    c.side = c.slot_begin < c.slot_end ? slot_side[c.slot_begin] : 0;
    for (std::uint32_t s = c.slot_begin; s < c.slot_end; ++s)
      if (slot_side[s] != c.side) c.side = 0;
  }
}

double EllipsoidalConnection::Tent::pdf(double t) const {
  if (t < g0 || t > g2) return 0.0;
  if (t < g1) return 2.0 * (t - g0) * r0;
  return 2.0 * (g2 - t) * r1;
}
double EllipsoidalConnection::Tent::inverse(double u) const {
  const double w = g2 - g0;
  if (u * w < g1 - g0) return g0 + std::sqrt(u * w * (g1 - g0));
  return g2 - std::sqrt(std::max(0.0, 1.0 - u) * w * (g2 - g1));
}

EllipsoidalConnection::EllipsoidalConnection(const ConnectionMesh& mesh)
    : m_mesh(mesh), m_query(mesh.bvh) {}

void EllipsoidalConnection::begin_window(const Vec3& f1, const Vec3& f2, double t0, double dt,
                                         int k0, int k1) {
  m_foci = Foci(f1, f2);
  m_same_foci = f1 == f2;
  m_t0 = t0;
  m_dt = dt;
  m_k0 = k0;
  m_k1 = k1;
  m_setups.clear();
  m_rates.clear();
  m_rate_taus.clear();
  m_slots.clear();
  m_ranges.clear();
  m_tri.clear();
  m_clustered = false;
  m_roulette_share = 0.0;
  if (k0 <= k1) m_query.set_foci(f1, f2);
}

std::size_t EllipsoidalConnection::query(const Vec3& f1, const Vec3& f2, double t0, double dt,
                                         int k0, int k1, Culling culling) {
  begin_window(f1, f2, t0, dt, k0, k1);
  m_culling = culling;
  if (k0 > k1) return 0;
  const double tau0 = std::max(0.0, t0 + k0 * dt), tau1 = t0 + (k1 + 1) * dt;
  if (culling != Culling::None) {
    m_query.query_slots(tau0, tau1, &m_slots, &m_ranges,
                        [&](std::uint32_t slot) { return !culled(slot); });
  } else {
    m_query.query_slots(tau0, tau1, &m_slots, &m_ranges, [](std::uint32_t) { return true; });
  }
  // One pass over the states (constructed and given their bins together).
  m_tri.clear();
  const double inv_dt = 1.0 / dt;
  for (std::size_t i = 0; i < m_slots.size(); ++i) {
    TriangleState& ts = m_tri.emplace_back();
    ts.k_first = std::max(k0, int(std::floor((m_ranges[i].min - t0) * inv_dt)));
    ts.k_last = std::min(k1, int(std::floor((m_ranges[i].max - t0) * inv_dt)));
  }
  return m_slots.size();
}

void EllipsoidalConnection::model_triangle(std::size_t i, EdgeDeficits* deficits) {
  TriangleState& ts = m_tri[i];
  ts.use_tent = false;
  ts.rate_model = false;
  ts.near_level_low = ts.near_level_high = false;
  ts.beta = 1.0;
  ts.strip = 0;
  if (!(ts.fine_model && ts.importance > 0.0 && ts.k_first <= ts.k_last)) return;
  model_tau(i, deficits);
  ts.rate_model = !ts.use_tent || ts.beta > kRateBeta;
}

void EllipsoidalConnection::set_roulette(double share, double u) {
  m_roulette_share = std::max(0.0, share);
  m_roulette_u = u;
}

// set_roulette's draw: the running sum of the keep probabilities q in query order, offset by u,
// keeps a triangle where it passes an integer (systematic sampling: probability exactly q for
// q < 1; only its fraction is carried). The triangles left are modelled in build_bins. (Sparing the
// triangles that hold a large share of some bin, so that a bin few triangles make is not left
// empty in most passes, measured worse: docs/rendering.md, "Roulette".)
void EllipsoidalConnection::apply_roulette() {
  double total = 0.0;
  std::size_t n = 0;
  for (const TriangleState& ts : m_tri)
    if (ts.importance > 0.0) {
      total += ts.importance;
      ++n;
    }
  const double threshold = n > 0 ? m_roulette_share * total / double(n) : 0.0;
  double sum = m_roulette_u;  // the running sum's fraction
  for (std::size_t i = 0; i < m_tri.size(); ++i) {
    TriangleState& ts = m_tri[i];
    if (ts.importance > 0.0 && ts.importance < threshold) {
      const double q = ts.importance / threshold;
      sum += q;
      if (sum >= 1.0) {
        sum -= 1.0;
        ts.importance = threshold;
        ts.inv_keep = 1.0 / q;
      } else {
        ts.importance = 0.0;
      }
    }
  }
}

// The tent's smallness test: the triangle's diameter below kTentSmall x its distance to the
// nearer focus. Every point of the triangle is within a diameter of each vertex, so that distance
// lies in [v - diameter, v] with v the nearest vertex distance (r1, r2: the vertices' distances
// to f1, f2); the exact distance is computed only when the test falls between the two.
bool EllipsoidalConnection::small_against_foci(std::size_t i, const std::array<double, 3>& r1,
                                               const std::array<double, 3>& r2) const {
  const std::uint32_t slot = m_slots[i];
  const double diam = m_mesh.slot_diameter[slot];
  const double v = std::min({r1[0], r1[1], r1[2], r2[0], r2[1], r2[2]});
  if (diam < kTentSmall * (v - diam)) return true;
  if (!(diam < kTentSmall * v)) return false;
  const Triangle& tri = m_mesh.bvh.slot_triangle(slot);
  const Vec3 &f1 = m_foci.f1, &f2 = m_foci.f2;
  // The sphere's exact range is 2 x the closest distance (geometry/closest_point.h), so half its
  // minimum is that distance bit for bit (unless it was clamped to the maximum).
  const PathLengthRange& range = m_ranges[i];
  const double near = m_same_foci ? (range.min < range.max ? 0.5 * range.min : distance_to(f1, tri))
                                  : std::min(distance_to(f1, tri), distance_to(f2, tri));
  return diam < kTentSmall * near;
}

void EllipsoidalConnection::model_tau(std::size_t i, EdgeDeficits* deficits) {
  TriangleState& ts = m_tri[i];
  const std::uint32_t slot = m_slots[i];
  const VertexDistances vd = vertex_distances(i);
  const std::array<double, 3>&r1 = vd.r1, &r2 = vd.r2, &d = vd.d;
  // The vertex values sorted (a three-element network: the same values as std::sort, without
  // its loop and branches).
  const double lo = std::min(d[0], d[1]), hi = std::max(d[0], d[1]);
  const double mid = std::max(lo, d[2]);
  const double g0 = std::min(lo, d[2]), g1 = std::min(mid, hi), g2 = std::max(mid, hi);
  const double width = g2 - g0;
  // The tent is built once, from its final vertices (its constructor divides twice).
  ts.use_tent = width > 1e-9 * g2 && g0 - m_ranges[i].min <= kTentMinGap * width &&
                small_against_foci(i, r1, r2);
  // Whether the strips fit is decided at the triangle's first pick (is_strip): at one sample per
  // bin most triangles are never picked.
  ts.strip = m_mesh.strips && width > 1e-9 * g2 ? -1 : 0;
  if (!ts.use_tent) {
    ts.tent = Tent(g0, g1, g2);
    return;
  }
  // The edges' midpoint deficits: the uniform share grows with the largest relative to the
  // tent's width, the tent's middle vertex is lowered by kTentPeakShift x their sum, and the pick
  // weights' bubble (BulgeCdf) takes each between the vertices in increasing path length.
  const auto& l2 = m_mesh.slot_edge_length2[slot];
  // Edge e joins vertices e and e + 1.
  const auto edge_deficit = [&](int e) {
    const int a = e, b = (e + 1) % 3;
    const double d1 = distance_deficit(l2[e], r1[a], r1[b]);
    return d1 + (m_same_foci ? d1 : distance_deficit(l2[e], r2[a], r2[b]));
  };
  const double e0 = edge_deficit(0), e1 = edge_deficit(1), e2 = edge_deficit(2);
  const double worst = std::max({0.0, e0, e1, e2}), sum = e0 + e1 + e2;
  // The edge between two vertices is the one that does not touch the third, v: selected in
  // registers (an array indexed by v made its load wait on the stores before it, a failed
  // store-to-load forwarding that was an eighth of this function's time).
  const auto opposite = [&](int v) { return v == 0 ? e1 : (v == 1 ? e2 : e0); };
  const std::uint8_t order = vertex_order(d);
  const double d01 = opposite((order >> 4) & 3), d12 = opposite(order & 3);
  deficits->d01 = d01;
  deficits->d12 = d12;
  deficits->d02 = opposite((order >> 2) & 3);
  ts.strip_g1 = g1;
  ts.tent = Tent(g0, std::max(g0, g1 - kTentPeakShift * sum), g2);
  ts.beta = std::clamp(kBetaGain * worst / width, kBetaMin, 1.0);
  // Judged here, with the deficits in registers (model_triangle reset both).
  if (!(ts.beta > kRateBeta)) {
    ts.near_level_low = d01 > kNearLevelDeficit * (g1 - g0);
    ts.near_level_high = d12 > kNearLevelDeficit * (g2 - g1);
  }
}

void EllipsoidalConnection::build() {
  const int nb = m_k1 - m_k0 + 1;
  m_bin_cands.assign(std::size_t(std::max(nb, 0)) + 1, 0);
  m_bin_weight.assign(std::size_t(std::max(nb, 0)), 0.0);
  m_bin_weight_all.assign(std::size_t(std::max(nb, 0)), 0.0);
  m_cands.clear();
  if (nb <= 0) return;
  if (m_clustered) {
    build_cluster_choices();
    return;
  }
  if (m_roulette_share > 0.0) apply_roulette();
  build_bins(0, std::uint32_t(m_slots.size()), m_k0, m_k1, m_bin_cands.data(), m_bin_weight.data(),
             m_bin_weight_all.data());
}

// The candidates of triangles [first, end) in bins k0..k1, appended to m_cands: offsets[0..nb]
// (absolute indices into m_cands) and the bins' weight totals, with and without visible shares.
void EllipsoidalConnection::build_bins(std::uint32_t first, std::uint32_t end, int k0, int k1,
                                       std::uint32_t* offsets, double* bin_weight,
                                       double* bin_weight_all) {
  const int nb = k1 - k0 + 1;
  const std::uint32_t base = std::uint32_t(m_cands.size());
  std::fill(offsets, offsets + nb + 1, 0u);
  std::fill(bin_weight, bin_weight + nb, 0.0);
  std::fill(bin_weight_all, bin_weight_all + nb, 0.0);
  for (std::uint32_t i = first; i < end; ++i) {
    const TriangleState& ts = m_tri[i];
    if (ts.importance > 0.0) add_span(ts.k_first, ts.k_last, k0, k1, offsets);
  }
  close_spans(offsets, nb, base);
  // Candidates of every bin in query order (spatially coherent), with their pick weights: the
  // importance times the triangle's area share in the bin and, for a tent, the integrand's fall
  // from the tent's mean tau to the bin's (small_patch_falloff).
  m_cands.resize(offsets[nb]);
  m_fill.assign(offsets, offsets + nb);
  for (std::uint32_t i = first; i < end; ++i) {
    const TriangleState& ts = m_tri[i];
    if (!(ts.importance > 0.0)) continue;
    EdgeDeficits deficits;
    model_triangle(i, &deficits);
    const PathLengthRange& r = m_ranges[i];
    const double inv_span = 1.0 / std::max(r.max - r.min, 1e-300);
    const int ka = std::max(ts.k_first, k0), kb = std::min(ts.k_last, k1);
    if (ts.use_tent) {
      tent_bins(i, ka, kb, k0, inv_span, deficits, bin_weight, bin_weight_all);
      continue;
    }
    // Where the tent does not fit but the triangle is modelled (its tau from measured rates),
    // its exact area in each bin (area_below at the bin's ends) instead of the uniform share,
    // times the integrand's fall from the centroid's tau (where the importance was taken) to the
    // bin's: a large triangle facing a spot holds most of its area in a few bins near its
    // minimum, whose picks at the uniform share carried many times their weight, and across a
    // large triangle the integrand falls as much as the area grows (area alone made a quad at
    // 80 degrees 2x worse; with the fall it is 2x better than the uniform share).
    const bool exact = !ts.use_tent && ts.rate_model;
    const SectionSetup* st = exact ? &setup_of(i) : nullptr;
    const double inv_area = exact ? 1.0 / std::max(st->area, 1e-300) : 0.0;
    double area_lo = -1.0;  // area_below at the current bin's lower end, carried likewise
    // The centroid's tau, for the exact-area weights' fall.
    double tau_c = 0.0;
    if (exact) {
      const Triangle& tri = m_mesh.bvh.slot_triangle(m_slots[i]);
      tau_c = m_foci.path_length((tri.p0 + tri.p1 + tri.p2) / 3.0);
    }
    for (int k = ka; k <= kb; ++k) {
      const double tau0 = std::max(0.0, m_t0 + k * m_dt), tau1 = m_t0 + (k + 1) * m_dt;
      const double lo = std::max(tau0, r.min), hi = std::min(tau1, r.max);
      const double len = std::max(0.0, hi - lo);  // 0: touches the bin in one tau, no measure
      double share = len * inv_span;
      if (exact) {
        const double a_lo = area_lo >= 0.0 ? area_lo : area_below(*st, lo - 2.0 * st->h);
        const double a_hi = area_below(*st, hi - 2.0 * st->h);
        area_lo = a_hi;
        share = std::max(0.0, a_hi - a_lo) * inv_area * falloff(tau_c, 0.5 * (lo + hi)) +
                kOverlapFloor * share;
      }
      const double w = len > 0.0 ? ts.importance * share : 0.0;
      bin_weight[k - k0] += w;
      m_cands[m_fill[std::size_t(k - k0)]++] = {i, -1, bin_weight[k - k0]};
      bin_weight_all[k - k0] += w * ts.inv_visible_share;
    }
  }
}

// tent_bins' loops; kFloored (the bubble not trusted): a bin's mass at least kBulgeTentFloor x
// the shifted tent's.
template <bool kFloored>
[[gnu::always_inline]] inline void EllipsoidalConnection::tent_weights(
    std::size_t i, int ka, int kb, int k0, double inv_span, const BulgeCdf& bulge,
    double* bin_weight, double* bin_weight_all) {
  const TriangleState& ts = m_tri[i];
  const PathLengthRange& r = m_ranges[i];
  // A copy: the weights' loop stores through m_cands and the bin sums, which the compiler cannot
  // tell from the triangle's state, so it reloaded the tent after every store (0.5 % of the
  // bunny's 1-sample pass).
  const Tent tent = ts.tent;
  const double tau_c = (tent.g0 + tent.g1 + tent.g2) / 3.0;
  const double t_first = std::max(std::max(0.0, m_t0 + ka * m_dt), r.min);
  double cdf_lo = bulge(t_first), tent_lo = kFloored ? tent.cdf(t_first) : 0.0;
  double lo[kTentChunk], hi[kTentChunk], len[kTentChunk], fall[kTentChunk], cdf_hi[kTentChunk];
  double tent_hi[kTentChunk];
  for (int first = ka; first <= kb; first += kTentChunk) {
    const int n = std::min(kTentChunk, kb - first + 1);
    for (int m = 0; m < n; ++m) {
      const int k = first + m;
      const double tau0 = std::max(0.0, m_t0 + k * m_dt), tau1 = m_t0 + (k + 1) * m_dt;
      lo[m] = std::max(tau0, r.min);
      hi[m] = std::min(tau1, r.max);
      len[m] = std::max(0.0, hi[m] - lo[m]);  // 0: touches the bin in one tau, no measure
      fall[m] = small_patch_falloff(tau_c, 0.5 * (lo[m] + hi[m]));
    }
    for (int m = 0; m < n; ++m) cdf_hi[m] = bulge(hi[m]);
    if (kFloored)
      for (int m = 0; m < n; ++m) tent_hi[m] = tent.cdf(hi[m]);
    for (int m = 0; m < n; ++m) {
      double mass = std::max(0.0, cdf_hi[m] - cdf_lo);  // 0: rounding where it is level
      cdf_lo = cdf_hi[m];
      if (kFloored) {
        mass = std::max(mass, kBulgeTentFloor * (tent_hi[m] - tent_lo));
        tent_lo = tent_hi[m];
      }
      const double share = (mass + kTentOverlapFloor * (len[m] * inv_span) +
                            gap_share(lo[m], hi[m], tent.g0, inv_span)) *
                           fall[m];
      const double w = len[m] > 0.0 ? ts.importance * share : 0.0;
      const std::size_t b = std::size_t(first + m - k0);
      bin_weight[b] += w;
      m_cands[m_fill[b]++] = {std::uint32_t(i), -1, bin_weight[b]};
      bin_weight_all[b] += w * ts.inv_visible_share;
    }
  }
}

// Tent triangle i's candidates in bins ka..kb: the weight of a bin is the importance times the
// bubble's mass (BulgeCdf) in the bin's overlap with the exact range, with the floor and the gap
// share, times the integrand's fall from the tent's mean tau (the path length's over the
// triangle, to first order) to the bin's middle (small_patch_falloff). Done in chunks of
// kTentChunk bins, each in three loops: the bins' overlaps and falls (which the compiler
// vectorizes), the CDF at their upper ends, then the weights, whose lower CDF is the previous
// bin's upper one (the same expressions as one loop over the bins, so the same bits;
// BM_ConnectionSetup's median 244 -> 224 us over seven alternating runs, docs/bench.md, "late
// night"). Compiled for AVX2 beside the baseline (ELLIPSIS_VECTOR_CLONES, tent_weights inlined
// into each clone): the 32 x 32 bunny's 1-sample pass 2,830 -> 2,670 M instructions, the same
// bits.
ELLIPSIS_VECTOR_CLONES void EllipsoidalConnection::tent_bins(std::size_t i, int ka, int kb, int k0,
                                                             double inv_span,
                                                             const EdgeDeficits& deficits,
                                                             double* bin_weight,
                                                             double* bin_weight_all) {
  if (ka > kb) return;
  const TriangleState& ts = m_tri[i];
  const BulgeCdf bulge(ts.tent.g0, ts.strip_g1, ts.tent.g2, deficits.d01, deficits.d12,
                       deficits.d02);
  if (bulge.trusted)
    tent_weights<false>(i, ka, kb, k0, inv_span, bulge, bin_weight, bin_weight_all);
  else
    tent_weights<true>(i, ka, kb, k0, inv_span, bulge, bin_weight, bin_weight_all);
}

// Candidates per bin from the candidates' bin spans, as a difference array (two updates per
// span, no loop over its bins): offsets[k + 1] += 1 where a span starts, offsets[k + 2] -= 1
// after it ends (unsigned wrap-around cancels in the prefix sums). offsets[0..nb] start at 0.
void EllipsoidalConnection::add_span(int k_first, int k_last, int k0, int k1,
                                     std::uint32_t* offsets) {
  const int a = std::max(k_first, k0), b = std::min(k_last, k1);
  if (a > b) return;
  ++offsets[std::size_t(a - k0) + 1];
  if (b < k1) --offsets[std::size_t(b - k0) + 2];
}

// The spans' difference array into CSR offsets (absolute: from `base`).
void EllipsoidalConnection::close_spans(std::uint32_t* offsets, int nb, std::uint32_t base) {
  for (int k = 1; k < nb; ++k) offsets[k + 1] += offsets[k];  // the counts per bin
  offsets[0] = base;
  for (int k = 0; k < nb; ++k) offsets[k + 1] += offsets[k];
}

double EllipsoidalConnection::bin_weight(int k) const {
  if (k < m_k0 || k > m_k1) return 0.0;
  return m_bin_weight[std::size_t(k - m_k0)];
}

double EllipsoidalConnection::bin_visible_share(int k) const {
  if (k < m_k0 || k > m_k1) return 1.0;
  const double all = m_bin_weight_all[std::size_t(k - m_k0)];
  return all > 0.0 ? std::min(1.0, m_bin_weight[std::size_t(k - m_k0)] / all) : 1.0;
}

const SectionSetup& EllipsoidalConnection::setup_of(std::size_t i) {
  // The tau-independent part of the section, once per (foci, triangle).
  TriangleState& ts = m_tri[i];
  if (ts.setup < 0) {
    ts.setup = std::int32_t(m_setups.size());
    const std::uint32_t slot = m_slots[i];
    const Triangle& tri = m_mesh.bvh.slot_triangle(slot);
    // On a sphere the triangle's frame is the scene's and its exact range the query's (the same
    // sphere_path_length_range, bit for bit): the setup is the centre's offsets alone.
    if (m_foci.h == 0.0 && !m_mesh.slot_sphere_frame.empty())
      m_setups.push_back(
          prepare_sphere_section(m_foci, tri, m_mesh.slot_sphere_frame[slot], m_ranges[i]));
    else
      m_setups.push_back(prepare_section(m_foci, tri, m_mesh.bvh.slot_cross(slot)));
  }
  return m_setups[std::size_t(ts.setup)];
}

// The tau sampler's numbers for candidate i in bin k (its tent's mass there, not the pick weight's
// bubble): the candidates store only what every one of them needs.
EllipsoidalConnection::Overlap EllipsoidalConnection::overlap(std::size_t i, int k) const {
  const TriangleState& ts = m_tri[i];
  const PathLengthRange& r = m_ranges[i];
  const double tau0 = std::max(0.0, m_t0 + k * m_dt), tau1 = m_t0 + (k + 1) * m_dt;
  Overlap o;
  o.lo = std::max(tau0, r.min);
  const double hi = std::min(tau1, r.max);
  o.len = std::max(0.0, hi - o.lo);
  if (ts.use_tent) {
    o.tent_lo = ts.tent.cdf(o.lo);
    o.tent_mass = ts.tent.cdf(hi) - o.tent_lo;
    const double inv_span = 1.0 / std::max(r.max - r.min, 1e-300);
    // The part below g0 takes its share of the weight (gap_share's) as a density uniform over
    // itself, not over the whole overlap: spread over the bin it was 1 / beta times too thin
    // there (20x on the bunny), and where the lowest edge is nearly level in path length (g1 - g0
    // below its deficit) the true density below g0 is near the tent's peak, so a sample there
    // carried 29x the weight of its triangle's other samples in the bin (docs/bench.md, "late
    // morning").
    o.gap = std::max(0.0, std::min(hi, ts.tent.g0) - o.lo);
    const double gap = o.gap * inv_span;
    const double weight = o.tent_mass + kTentOverlapFloor * o.len * inv_span + gap;
    o.gamma = o.tent_mass > 0.0 && o.gap > 0.0 ? gap / weight : 0.0;
    o.beta = o.tent_mass > 0.0 ? ts.beta : 1.0;
  }
  return o;
}

double EllipsoidalConnection::pdf_tau(const TriangleState& ts, const Overlap& o, double tau) const {
  // Uniform share of the tau density in this bin (overlap()).
  const double beta = o.beta;
  if (o.rate >= 0) return beta / o.len + (1.0 - beta) * rate_density(o, tau) / o.rate_mass;
  const double in_gap = o.gamma > 0.0 && tau < o.lo + o.gap ? o.gamma / o.gap : 0.0;
  if (!(beta < 1.0)) return in_gap + (1.0 - o.gamma) * beta / o.len;
  return in_gap + (1.0 - o.gamma) * (beta / o.len + (1.0 - beta) * ts.tent.pdf(tau) / o.tent_mass);
}

bool EllipsoidalConnection::sample(int k, double u, double u_arc, ConnectionSample* out) {
  if (m_clustered) return sample_clustered(k, u, u_arc, out);
  return sample_triangle(bin_begin(k), bin_end(k), k, u, u_arc, 1.0, out);
}

// The candidate of [c0, c1) (c0 < c1) whose running-sum interval holds t.
// std::upper_bound over [c0, c1 - 1) in its branch-free form (the halving steps select with a
// conditional move; the comparisons depend on t, and their branches mispredicted): the first
// candidate whose running sum exceeds t, or the last one.
std::uint32_t EllipsoidalConnection::pick(std::uint32_t c0, std::uint32_t c1, double t) const {
  const Candidate* base = m_cands.data() + c0;
  std::uint32_t len = c1 - 1 - c0;
  if (len == 0) return c0;
  while (len > 1) {
    const std::uint32_t half = len / 2;
    base = t < base[half].cdf ? base : base + half;
    len -= half;
  }
  return std::uint32_t(base - m_cands.data()) + (t < base->cdf ? 0u : 1u);
}

// u in [0, 1) over a list ending at c1 (not empty) as a running-sum target below the list's total
// (*total: the last candidate's running sum, the bin's weight). The choice is u's candidate
// under the normalised CDF; scaling the target instead of every candidate leaves the build
// without a normalising pass (~4 % of a 1-sample bunny render). A product u x total rounded up to
// the total is taken just below it: the last candidate of positive weight still holds it.
double EllipsoidalConnection::pick_target(std::uint32_t c1, double u, double* total) const {
  *total = m_cands[c1 - 1].cdf;
  return std::min(u * *total, std::nextafter(*total, 0.0));
}

// One sample among the candidates [c0, c1) of bin k, u in [0, 1) over their CDF; p_outer is the
// probability of having come to this list (a cluster's, or 1).
bool EllipsoidalConnection::sample_triangle(std::uint32_t c0, std::uint32_t c1, int k, double u,
                                            double u_arc, double p_outer, ConnectionSample* out) {
  if (c0 == c1) return false;
  double total = 0.0;
  const double t = pick_target(c1, u, &total);
  const std::uint32_t j = pick(c0, c1, t);
  const Candidate& c = m_cands[j];
  const double c_lo = j > c0 ? m_cands[j - 1].cdf : 0.0, w = c.cdf - c_lo;
  if (!(w > 0.0)) return false;  // a list whose weights are all 0 (a cluster's bin it only touches)
  const TriangleState& ts = m_tri[c.index];
  const double v = std::clamp((t - c_lo) / w, 0.0, 1.0);
  if (is_strip(c.index))
    return sample_strip(c.index, k, v, u_arc, ts.inv_keep / (p_outer * (w / total)), out);
  Overlap o = overlap(c.index, k);
  apply_rate_model(j, &o);
  const double beta = o.beta;
  // tau from the density pdf_tau: the measured rates (their uniform share built in, beta = 0),
  // or the mixture gamma * uniform below g0 + (1 - gamma) (beta * uniform + (1 - beta) * tent),
  // restricted to the overlap. (Inverting the tent's mixture as one density, as the rates are,
  // changed nothing measurable on the bunny.)
  double tau;
  const double vg = o.gamma > 0.0 ? std::max(0.0, v - o.gamma) / (1.0 - o.gamma) : v;
  if (o.rate >= 0) {
    tau = std::clamp(sample_rate_model(o, v), o.lo, o.lo + o.len);
  } else if (v < o.gamma) {
    tau = o.lo + (v / o.gamma) * o.gap;
  } else if (vg < beta) {
    tau = o.lo + (vg / beta) * o.len;
  } else {
    const double vt = (vg - beta) / (1.0 - beta);
    tau = std::clamp(ts.tent.inverse(o.tent_lo + vt * o.tent_mass), o.lo, o.lo + o.len);
  }
  const double ptau = pdf_tau(ts, o, tau);
  if (!(ptau > 0.0)) return false;
  EllipseSection sec;
  if (!compute_section(setup_of(c.index), tau, &sec)) return false;
  ArcSample smp;
  if (!sample_arcs(sec, u_arc, &smp)) return false;
  out->x = smp.x;
  out->triangle = triangle(c.index);
  out->tau = tau;
  out->inv_pdf = smp.weight() * ts.inv_keep / (p_outer * (w / total) * ptau);
  return true;
}

double EllipsoidalConnection::pdf(int k, std::uint32_t id, const Vec3& x) {
  if (m_clustered) throw std::logic_error("EllipsoidalConnection::pdf: not for query_clusters");
  if (k < m_k0 || k > m_k1) return 0.0;
  for (std::uint32_t j = bin_begin(k); j < bin_end(k); ++j) {
    const Candidate& c = m_cands[j];
    if (triangle(c.index) != id) continue;
    const double w = weight_of(bin_begin(k), j);
    if (!(w > 0.0)) continue;
    if (is_strip(c.index))  // its density by area given the triangle, times the pick's
      return strip_pdf(c.index, k, x) * (w / m_cands[bin_end(k) - 1].cdf);
    const double tau = m_foci.path_length(x);
    Overlap o = overlap(c.index, k);
    apply_rate_model(j, &o);
    if (tau < o.lo || tau > o.lo + o.len) return 0.0;
    EllipseSection sec;
    if (!compute_section(setup_of(c.index), tau, &sec)) return 0.0;
    // x's eccentric angle on the section, and whether the clipped arcs hold it.
    const Vec3 q = x - sec.centre;
    const double phi = ArcSet::wrap(std::atan2(q.dot(sec.a2) / sec.m2, q.dot(sec.a1) / sec.m1));
    bool inside = false;
    for (int a = 0; a < sec.arcs.count; ++a)
      inside |= ArcSet::wrap(phi - sec.arcs.arcs[a].start) <= sec.arcs.arcs[a].length;
    const double m = sec.measure(phi);
    if (!inside || !(m > 0.0)) return 0.0;
    const double p = w / m_cands[bin_end(k) - 1].cdf;  // its probability in the bin
    return p * pdf_tau(m_tri[c.index], o, tau) / (sec.total_angle() * m * m_tri[c.index].inv_keep);
  }
  return 0.0;
}

}  // namespace ellipsis
