// The ellipsoidal connection (Pediredla et al. 2019, section 4; docs/rendering.md): given two
// foci f1, f2 and a window of path-length bins, choose a triangle and a path length tau in a
// bin, and a point x on the triangle's section with the spheroid |x - f1| + |x - f2| = tau,
// with the density of that choice, so that g(x) * inv_pdf estimates the integral of g over the
// part of the scene whose path length lies in the bin. Every sample lands in its bin.
//
// The three-bounce estimator calls it with the wall spots (l, s) as foci; longer paths call it
// with the ends of a prefix and a suffix (the foci need not lie on the wall, and f1 = f2 is the
// sphere). The caller states how much each triangle matters (its importance: the integrand's
// size, visibility hints); the connection models how its area spreads over tau:
//   1. query: one culling-BVH query for the window; each triangle whose exact path-length range
//      meets a bin becomes a candidate of that bin;
//   2. build: pick weights w_j = importance x (the triangle's area share in the bin by a "tent"
//      model of its path-length distribution, its peak lowered for the path length's convexity,
//      floored by the tau-overlap length) x the integrand's fall from the tent's mean tau to the
//      bin's (small_patch_falloff), so p_j > 0 wherever the triangle has area in the bin and
//      importance > 0;
//   3. sample: one number picks (j, tau) jointly: j by inverse CDF, then tau in the part of
//      the bin inside j's range from the tent density mixed with a uniform one (the uniform
//      share grows with how far the tent is from exact), or, where the tent fits badly, from
//      the area rate measured at a few taus of the overlap when j is first picked
//      (ellipsoidal_connection_rates.cpp); a second number picks the point
//      uniformly in angle on the section's arcs (geometry/arc_sampling.h), weighted by the
//      measure M = dA / (dtau dphi);
//   inv_pdf = M / (pdf_angle p_j pdf_tau): the area per sample. A triangle whose path length
//   rises along every line of the strip parametrization (ConnectionMesh::strips;
//   ellipsoidal_connection_strips.cpp) takes its point uniformly by area in its part of the bin
//   instead: the same number's residual and the second number give a level of the linear
//   interpolant of path length and a place along that level's segment, between the levels where
//   that line reaches the bin's ends; inv_pdf = the area of the line's part / p_j.
// Two-level choice (for meshes too large for step 1 to touch every triangle of every scan point;
// docs/rendering.md, "Clusters"): query_clusters replaces step 1 by the mesh's clusters (BVH
// subtrees of at most ConnectionMesh::kClusterTriangles triangles, with their box's conservative
// path-length range), the caller sets each cluster's importance, build() makes the bins' cluster
// choices (weight = importance x the share of the cluster's range in the bin), and sample()
// picks a cluster, then, inside it, a triangle exactly as in step 2-3. A cluster's triangles are
// set up (exact ranges, the caller's importance through a callback, the tau model, per-bin
// choices) the first time a sample picks it, once per foci: the setup grows with the samples,
// not with the mesh. The pick probability is P(cluster | bin) x P(triangle | cluster, bin).
// Not thread-safe: one connection per thread (the BVH is shared, read-only). After warm-up it
// allocates nothing in its hot path.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "ellipsis/geometry/bvh.h"
#include "ellipsis/geometry/bvh_query.h"
#include "ellipsis/geometry/ellipse_section.h"
#include "ellipsis/render/bulge_cdf.h"

namespace ellipsis {

// The tau-independent shape data of the BVH's triangles that the tau model uses, built once per
// scene and shared by every connection.
struct ConnectionMesh {
  // Triangles per cluster, at most: the per-foci cost is (clusters + opened clusters x their
  // triangles), least near sqrt(triangles x cluster cost / (samples x triangle cost)), which
  // is ~10-20 for 10^5-10^6 triangles at ~10^3 samples per scan point.
  static constexpr std::uint32_t kClusterTriangles = 16;
  struct Cluster {
    std::uint32_t slot_begin = 0, slot_end = 0;  // its triangles: these BVH leaf slots
    Box3 box;
    double area = 0;                   // total area of its triangles
    std::uint32_t representative = 0;  // original id of its largest triangle
    Vec3 centroid = Vec3::Zero();      // of its area
    // Its moments in single precision (models only, never a bound): a scan point's setup reads
    // every cluster, and on the 940,544-triangle bunny (16x16 scan, 4 samples) these three in
    // double made the render 1.11-1.14 s against 0.94-0.95 s (two runs of 6).
    Eigen::Matrix3f spread = Eigen::Matrix3f::Zero();  // covariance of its area about centroid
    // The cone of its triangles' normals: the unit axis (their area-weighted mean) and the cosine
    // and sine of the half-angle holding every normal (cone_cos = -1: all directions).
    Vec3 normal = Vec3::UnitZ();
    double cone_cos = 1, cone_sin = 0;
    // sum over its triangles of area x n n^T: for unit directions a, b, a^T moment b is the
    // area-weighted sum of the cosines' product (n.a)(n.b) (where no term is negative).
    Eigen::Matrix3f normal_moment = Eigen::Matrix3f::Zero();
    // sum over its triangles of area x (g - centroid) n^T, g the triangle's centroid: how its
    // normals turn across it (cosine_weighted_offset).
    Eigen::Matrix3f offset_normal = Eigen::Matrix3f::Zero();
    std::int8_t side = 0;  // its triangles' common slot_side (0: mixed, or not a solid's)

    // The mean of grad . (x - centroid) over its area weighted by (n.a)(n.b): the first-order
    // offset of the path length's mean from the centroid's where the importance weights the
    // area by the cosines' product (grad the path length's gradient at the centroid, a and b
    // the unit directions to the foci). With n = normal + dn, n n^T = normal normal^T +
    // normal dn^T + dn normal^T + O(dn^2), and sum area (g - centroid) = 0, so the weighted sum
    // is (normal.a) grad^T offset_normal b + (normal.b) grad^T offset_normal a to first order in
    // the normals' spread. 0 where the weights' sum a^T normal_moment b is not positive.
    double cosine_weighted_offset(const Vec3& grad, const Vec3& a, const Vec3& b) const {
      const double weight = a.dot(normal_moment.cast<double>() * b);
      if (!(weight > 0.0)) return 0.0;
      const Vec3 w = offset_normal.cast<double>().transpose() * grad;
      return (normal.dot(a) * w.dot(b) + normal.dot(b) * w.dot(a)) / weight;
    }
  };
  // solid_side: per original id, +1 / -1 where the triangle bounds a closed solid with its
  // normal pointing out of / into it, 0 elsewhere (scene/closed_solids.h); empty: all 0.
  explicit ConnectionMesh(const PathLengthBvh& bvh,
                          const std::vector<std::int8_t>& solid_side = {});
  const PathLengthBvh& bvh;
  std::vector<double> area, diameter;  // by original id
  // In the BVH's leaf order (a scan point's setup reads them in that order: on 10^6 triangles
  // reads by original id missed the cache on nearly every triangle of an opened cluster):
  std::vector<Vec3> slot_normal;                         // unit normals
  std::vector<double> slot_area, slot_diameter;          // area and diameter
  std::vector<std::array<double, 3>> slot_edge_length2;  // |p1-p0|^2, |p2-p1|^2, |p0-p2|^2
  std::vector<std::int8_t> slot_side;                    // solid_side
  // The triangles' sphere frames (geometry/ellipse_section.h), for the setups of foci f1 = f2,
  // when the mesh has at most kSphereFrameTriangles triangles (empty above: each setup makes its
  // own). On the bunny confocal at 16 samples the setups of the picked triangles were 7 % of the
  // render with their frames made per scan point.
  static constexpr std::size_t kSphereFrameTriangles = 65536;  // ~12 MB of frames at most
  std::vector<SphereSectionFrame> slot_sphere_frame;
  // render.strips: whether the connections of this mesh sample the triangles the strip sampler
  // fits by area (EllipsoidalConnection::sample_strip).
  bool strips = true;
  std::vector<Cluster> clusters;  // a cut of the BVH, in leaf order
};

// The highest BVH nodes with at most kClusterTriangles triangles, in leaf order (for
// ConnectionMesh::clusters; area by original id, slot_normal in leaf order).
std::vector<ConnectionMesh::Cluster> cut_clusters(const PathLengthBvh& bvh,
                                                  const std::vector<double>& area,
                                                  const std::vector<Vec3>& slot_normal);

// What the caller knows of one triangle (by its BVH leaf slot) when a cluster opens: the
// arguments of set_importance.
struct TriangleImportance {
  double importance = 0;
  bool fine_model = true;
  double visible_share = 1;
};

struct ConnectionSample {
  Vec3 x = Vec3::Zero();
  std::uint32_t triangle = 0;  // original triangle id
  double tau = 0.0;            // wall-to-wall path length |x - f1| + |x - f2|
  double inv_pdf = 0.0;        // area per sample: g(x) * inv_pdf estimates the bin's integral
};

// Which triangles a query skips before their exact range, because they carry no path
// f1 -> x -> f2 at all:
//   None: none;
//   OppositeSides: those with f1 and f2 not strictly on one side of their plane (the opaque
//     rule of docs/conventions.md);
//   BackFaces: those too, and on a closed solid's face (ConnectionMesh::slot_side) those with a
//     focus not strictly on its outer side: x is then occluded from that focus
//     (scene/closed_solids.h). Only for foci outside every closed solid (wall spots), and only
//     where visibility is on.
enum class Culling { None, OppositeSides, BackFaces };

class EllipsoidalConnection {
 public:
  explicit EllipsoidalConnection(const ConnectionMesh& mesh);

  // Step 1: binds the foci and the bins k0..k1 of width dt, bin k = [t0 + k dt, t0 + (k+1) dt)
  // clipped at tau >= 0. Returns the number of triangles that can reach the window; the caller
  // then sets each one's importance (default 0: never chosen).
  // `culling` skips the triangles that carry no path (Culling).
  std::size_t query(const Vec3& f1, const Vec3& f2, double t0, double dt, int k0, int k1,
                    Culling culling = Culling::None);
  std::uint32_t triangle(std::size_t i) const { return m_mesh.bvh.order()[m_slots[i]]; }
  std::uint32_t slot(std::size_t i) const { return m_slots[i]; }  // its BVH leaf slot
  const PathLengthRange& range(std::size_t i) const { return m_ranges[i]; }
  // importance >= 0 (0: the triangle cannot contribute, e.g. the opaque rule); fine_model false
  // makes its tau density uniform (for triangles the caller expects to contribute little).
  // visible_share in (0, 1]: the factor of importance that is the caller's guess of how much of
  // the triangle is unoccluded (1: no guess); only bin_visible_share() reads it.
  void set_importance(std::size_t i, double importance, bool fine_model = true,
                      double visible_share = 1.0);
  // Russian roulette on the window's least important triangles (single level only; call after
  // query(), before the importances: docs/rendering.md, "Roulette"). At build(), a triangle
  // whose importance is below `share` x the mean importance of the window's triangles is kept
  // with probability q = importance / threshold and then weighs as the threshold, its samples'
  // inv_pdf divided by q (Horvitz-Thompson), so each bin's estimate keeps its expectation over
  // the roulette. The keeps are one systematic sample in query order (spatially coherent) from
  // u in [0, 1): each triangle's inclusion probability is exactly its q, and neighbours share
  // the draws. share 0 (the default after every query): off. pdf() then includes the keep
  // probability.
  void set_roulette(double share, double u);
  // Triangle i's importance as the pick weights use it: set_importance's, or after build() with
  // the roulette, 0 (left out) or the threshold (kept).
  double pick_importance(std::size_t i) const { return m_tri[i].importance; }

  // Two-level step 1: the clusters whose conservative range meets the window; their triangles'
  // importance comes from `triangle_importance(slot)` when a sample first picks them. Then
  // set_importance(i, ...) sets cluster i's importance (fine_model is ignored), and build() makes
  // the cluster choices.
  std::size_t query_clusters(const Vec3& f1, const Vec3& f2, double t0, double dt, int k0, int k1,
                             Culling culling,
                             std::function<TriangleImportance(std::uint32_t)> triangle_importance);
  // Cluster i of the last query_clusters: its index in ConnectionMesh::clusters.
  std::uint32_t cluster(std::size_t i) const { return m_cluster_ids[i]; }
  bool clustered() const { return m_clustered; }

  // Step 2: the candidates of every bin and their pick weights.
  void build();
  int first_bin() const { return m_k0; }
  int last_bin() const { return m_k1; }
  // Sum of bin k's pick weights: the importance-weighted area in the bin (0: nothing to pick).
  double bin_weight(int k) const;
  // bin_weight(k) over the same sum without the visible shares: the share of the bin's weight
  // the caller expects unoccluded (1 without guesses; meaningful where bin_weight(k) > 0).
  double bin_visible_share(int k) const;

  // Step 3: one sample of bin k (bin_weight(k) > 0) from two uniform numbers in [0, 1); u
  // stratified over a bin's samples stratifies the triangle choice and tau. False when the
  // sample lands on no arc (a tangency within rounding): it then contributes 0.
  bool sample(int k, double u, double u_arc, ConnectionSample* out);
  // The area density of sample() at x on triangle id for bin k (0 where it cannot land), times
  // the triangle's keep probability under the roulette (what a sample's inv_pdf inverts).
  double pdf(int k, std::uint32_t id, const Vec3& x);

  // A triangle's three vertex values (path lengths) in a stable increasing order: the index of
  // the lowest in bits 0-1, the middle one's in bits 2-3, the highest one's in bits 4-5.
  static std::uint8_t vertex_order(const std::array<double, 3>& d);

 private:
  struct Tent {  // see ellipsoidal_connection.cpp
    double g0 = 0, g1 = 0, g2 = 0, r0 = 0, r1 = 0;
    Tent() = default;
    Tent(double a, double b, double c);
    double width() const { return g2 - g0; }
    double cdf(double t) const;
    double pdf(double t) const;
    double inverse(double u) const;
  };
  // A triangle in one bin. Kept small (the build writes one per triangle and bin it spans,
  // ~10^4 per scan point on the bunny): what only the chosen one needs is recomputed on pick.
  struct Candidate {
    // Left unset by default: build() writes every candidate it makes room for, and zeroing the
    // ~10^4 a scan point makes first (256 KB) cost ~1 % of a 1-sample bunny render.
    Candidate() {}
    Candidate(std::uint32_t i, std::int32_t r, double c) : index(i), rates(r), cdf(c) {}
    std::uint32_t index;  // into m_slots
    std::int32_t rates;   // its measured-rate nodes in m_rates, once picked (-1: none yet)
    // The running sum of the bin's pick weights up to and including it. Its own weight is the
    // step from the previous one's (weight_of): the width of the interval a pick lands in, so
    // the probability is the pick's own, and 16 bytes a candidate instead of 24 (a scan point
    // writes ~10^4 of them, and its working set is about the size of a core's L2 cache).
    double cdf;
  };
  // The part of bin k inside candidate i's path-length range, and its tent mass there.
  struct Overlap {
    double lo = 0, len = 0;             // [lo, lo + len]
    double tent_lo = 0, tent_mass = 0;  // tent CDF at lo, and its mass over the overlap
    double beta = 1;                    // uniform share of the tau density in this bin
    // The overlap's part below a tent's lowest vertex value, [lo, lo + gap), and the share gamma
    // of the tau density uniform over it (the rest: beta and the tent, as above).
    double gap = 0, gamma = 0;
    // The measured-rate model (ellipsoidal_connection_rates.cpp), where the tent fits badly:
    // dA/dtau times the integrand's fall with tau at kRateNodes taus of the overlap, piecewise
    // linear between them, the first piece rising as a square root where the section is born
    // inside the bin (and ending at the lowest vertex's tau where that comes first); the other
    // pieces split the rest evenly, except that each of the rate's kinks inside it (an edge's
    // minimum, a vertex value: rate_nodes) takes the node nearest to it.
    std::int32_t rate = -1;  // the nodes in m_rates and m_rate_taus (-1: the tent's or uniform)
    bool sqrt_start = false;
    double rate_floor = 0;  // added to every node: the uniform share
    double rate_mass = 0;   // the model's integral over the overlap
  };
  // Pieces of the measured-rate model per bin. With even nodes 2 pieces made a bunny render's
  // error larger than the tent's, 4 gained less than 8, 16 no more than 8. With nodes at the
  // rate's kinks (rate_nodes), on the 32x32 bunny at 4 samples (seeds 1-4): 8 pieces 0.970 %,
  // 12 0.952 %, 16 0.945 % (even nodes, 8: 0.998 %), for 0 / +2.1 / +4.4 % instructions.
  static constexpr int kRatePieces = 12, kRateNodes = kRatePieces + 1;
  // The integrand's fall with tau, as a factor relative to tau_ref: the two segments to the foci
  // give 1 / (r1 r2)^2, and r1 r2 <= (tau / 2)^2, so (tau_ref / tau)^4. It shapes the measured
  // rates (ellipsoidal_connection_rates.cpp) and the exact-area pick weights (build_bins).
  static double falloff(double tau_ref, double tau) {
    const double q = tau_ref / tau;
    return (q * q) * (q * q);
  }
  // The same fall on a patch small against its distance to the foci (a tent triangle, a
  // cluster's bump), where more of the integrand is known: on the patch's plane the cosines at x
  // are exactly d1 / r1 and d2 / r2 (the foci's distances to the plane over theirs to x), and the
  // cosines at the foci's own surfaces (the wall for wall spots, a prefix's or suffix's last
  // vertex otherwise) are x's distances to those surfaces' planes over r1 and r2, nearly the
  // same over the patch, so the integrand goes as 1 / (r1 r2)^4, (tau_ref / tau)^8. The pick
  // weights times it track a triangle's share across its bins: on the bunny at 8 samples rel L2
  // 1.25 % -> 1.12 % (exponent 4: 1.17 %, 6: 1.15 %, 10 and 12: 1.11 %), at 1 sample 6.25 % ->
  // 5.47 %. (Large triangles keep falloff: a quad at 80 degrees, whose depth varies along it,
  // was 1.3x worse with the eighth power.)
  static double small_patch_falloff(double tau_ref, double tau) {
    const double q2 = (tau_ref / tau) * (tau_ref / tau), q4 = q2 * q2;
    return q4 * q4;
  }
  struct TriangleState {
    Tent tent;
    double importance = 0;
    double inv_visible_share = 1;  // 1 / visible_share of set_importance
    double beta = 1;               // uniform share of its tau density
    double inv_keep = 1;           // 1 / the roulette's probability of keeping it (set_roulette)
    int k_first = 0, k_last = -1;  // the bins its exact range spans
    bool use_tent = false;
    bool fine_model = false;  // set_importance's, kept for the tau model's deferred build
    // tau from the measured-rate model instead of the tent in every bin (a tent triangle takes
    // it in its first bin, where its section is born below the tent's lowest vertex, and in its
    // bins over a nearly level piece: near_level_low below the middle vertex, near_level_high
    // above it, kNearLevelDeficit)
    bool rate_model = false;
    bool near_level_low = false, near_level_high = false;
    std::int32_t setup = -1;  // its SectionSetup in m_setups, once a sample needed it
    // Sampled by area in its strips (sample_strip): 1 where its path length rises along every
    // line of the strip parametrization (strip_fits), 0 where not, -1 until its first pick
    // (is_strip); its vertices' order by path length (two bits per rank) and the interpolant's
    // middle value (model_tau sets the latter for every tent triangle: BulgeCdf's).
    std::int8_t strip = 0;
    std::uint8_t strip_order = 0;
    double strip_g1 = 0;
  };
  // A tent triangle's edge deficits between its vertices in increasing path length (q0 q1,
  // q1 q2, q0 q2): the quadratic's bubble under the interpolant (bulge_cdf.h). Only its pick
  // weights need them, built right after its model (build_bins), so they are not kept.
  struct EdgeDeficits {
    double d01 = 0, d12 = 0, d02 = 0;
  };
  // The strip sampler (ellipsoidal_connection_strips.cpp): a strip triangle in bin k, its
  // vertices in increasing path length, the area density over the levels of the linear
  // interpolant of path length, and the bin's ends; line s of its parametrization, straight
  // below and above the middle level (its point there, and its directions per unit level).
  struct Strip {
    Vec3 q0, q1, q2;
    Tent linear;
    double tau0 = 0, tau1 = 0;
  };
  struct StripLine {
    Vec3 kink, lower, upper;
  };
  bool is_strip(std::size_t i);
  bool strip_fits(std::size_t i, const std::array<double, 3>& r1, const std::array<double, 3>& r2,
                  const std::array<double, 3>& d);
  void strip_of(std::size_t i, int k, Strip* st) const;
  static StripLine strip_line(const Strip& st, double s);
  static Vec3 line_point(const Strip& st, const StripLine& line, double t);
  double leave_spheroid(const Vec3& p, const Vec3& dir, double target) const;
  double strip_level(const Strip& st, const StripLine& line, double kink_tau, double target) const;
  bool strip_span(const Strip& st, const StripLine& line, double* t_lo, double* t_hi) const;
  bool sample_strip(std::size_t i, int k, double v, double u_arc, double weight,
                    ConnectionSample* out) const;
  double strip_pdf(std::size_t i, int k, const Vec3& x) const;

  struct VertexDistances {
    std::array<double, 3> r1, r2, d;  // to f1, to f2, and their sums (the path lengths)
  };
  VertexDistances vertex_distances(std::size_t i) const;
  void model_tau(std::size_t i, EdgeDeficits* deficits);
  bool small_against_foci(std::size_t i, const std::array<double, 3>& r1,
                          const std::array<double, 3>& r2) const;
  void set_triangle_importance(std::size_t i, double importance, bool fine_model,
                               double visible_share);
  void model_triangle(std::size_t i, EdgeDeficits* deficits);
  void apply_roulette();
  // Inline: the query tests every triangle it reaches (~4,000 per bunny pair), and the call cost
  // as much as the test.
  [[gnu::always_inline]] bool culled(std::uint32_t slot) const {
    // Culling (above) of the triangle in `slot` for the current foci: the opaque rule, f1 and f2
    // not strictly on one side of its plane; with BackFaces on a closed solid's face, either
    // focus not strictly on its outer side. With f1 = f2 the two heights are the same bits.
    if (m_culling == Culling::None) return false;
    const Vec3& n = m_mesh.slot_normal[slot];
    const Vec3& p0 = m_mesh.bvh.slot_triangle(slot).p0;
    const double h1 = n.dot(m_foci.f1 - p0), h2 = m_same_foci ? h1 : n.dot(m_foci.f2 - p0);
    const int side = m_culling == Culling::BackFaces ? m_mesh.slot_side[slot] : 0;
    if (side == 0) return !(h1 * h2 > 0.0);
    return !(side * h1 > 0.0 && side * h2 > 0.0);
  }
  bool cluster_culled(const ConnectionMesh::Cluster& cl) const;
  std::uint32_t pick(std::uint32_t c0, std::uint32_t c1, double t) const;
  double pick_target(std::uint32_t c1, double u, double* total) const;
  // Candidate j's pick weight in its list [c0, ...): its step of the running sum.
  double weight_of(std::uint32_t c0, std::uint32_t j) const {
    return j > c0 ? m_cands[j].cdf - m_cands[j - 1].cdf : m_cands[j].cdf;
  }
  struct ClusterState {
    std::int32_t bins = -1;  // once open: its per-bin offsets in m_open_bins (k_first..k_last+1)
    int k_first = 0, k_last = -1;
  };
  void begin_window(const Vec3& f1, const Vec3& f2, double t0, double dt, int k0, int k1);
  void add_triangle(std::uint32_t slot, const PathLengthRange& range);
  void open_cluster(std::size_t c);
  void build_bins(std::uint32_t first, std::uint32_t end, int k0, int k1, std::uint32_t* offsets,
                  double* bin_weight, double* bin_weight_all);
  // build_bins for a tent triangle, ka..kb its bins in the window, in chunks of kTentChunk.
  static constexpr int kTentChunk = 16;
  template <bool kFloored>
  void tent_weights(std::size_t i, int ka, int kb, int k0, double inv_span, const BulgeCdf& bulge,
                    double* bin_weight, double* bin_weight_all);
  void tent_bins(std::size_t i, int ka, int kb, int k0, double inv_span,
                 const EdgeDeficits& deficits, double* bin_weight, double* bin_weight_all);
  static void add_span(int k_first, int k_last, int k0, int k1, std::uint32_t* offsets);
  static void close_spans(std::uint32_t* offsets, int nb, std::uint32_t base);
  bool sample_triangle(std::uint32_t c0, std::uint32_t c1, int k, double u, double u_arc,
                       double p_outer, ConnectionSample* out);
  // The two-level parts (ellipsoidal_connection_clusters.cpp).
  void set_cluster_importance(std::size_t i, double importance, double visible_share);
  void build_cluster_choices();
  bool sample_clustered(int k, double u, double u_arc, ConnectionSample* out);
  Overlap overlap(std::size_t i, int k) const;
  const SectionSetup& setup_of(std::size_t i);
  double pdf_tau(const TriangleState& ts, const Overlap& o, double tau) const;
  // The measured-rate parts (ellipsoidal_connection_rates.cpp): candidate j's nodes (measured
  // the first time it is picked) into o, when its triangle has the model.
  void apply_rate_model(std::uint32_t j, Overlap* o);
  double rate_density(const Overlap& o, double tau) const;
  int rate_piece(const Overlap& o, double tau, double* f) const;
  void rate_nodes(std::size_t i, double lo, double hi, double first, double* taus) const;
  double sample_rate_model(const Overlap& o, double w) const;
  std::uint32_t bin_begin(int k) const { return m_bin_cands[std::size_t(k - m_k0)]; }
  std::uint32_t bin_end(int k) const { return m_bin_cands[std::size_t(k - m_k0) + 1]; }

  const ConnectionMesh& m_mesh;
  PathLengthQuery m_query;
  Foci m_foci;
  bool m_same_foci = false;                       // f1 == f2 (confocal)
  double m_roulette_share = 0, m_roulette_u = 0;  // set_roulette
  double m_t0 = 0, m_dt = 1;
  int m_k0 = 0, m_k1 = -1;
  std::vector<std::uint32_t> m_slots;     // BVH leaf slots of the triangles reaching the window
  std::vector<PathLengthRange> m_ranges;  // their exact ranges, parallel to m_slots
  std::vector<TriangleState> m_tri;       // parallel to m_slots
  std::vector<Candidate> m_cands;         // every bin's candidates, CSR by m_bin_cands
  std::vector<std::uint32_t> m_bin_cands, m_fill;
  std::vector<double> m_bin_weight, m_bin_weight_all;  // with and without the visible shares
  std::vector<SectionSetup> m_setups;
  std::vector<double> m_rates;      // the measured-rate nodes of the candidates picked so far
  std::vector<double> m_rate_taus;  // and their taus (kRateNodes each, increasing)
  // Two-level state (query_clusters): the candidate clusters, their range and state, the
  // callback, and the opened clusters' per-bin offsets into m_cands (after the cluster choices).
  bool m_clustered = false;
  Culling m_culling = Culling::None;
  std::function<TriangleImportance(std::uint32_t)> m_triangle_importance;
  std::vector<std::uint32_t> m_cluster_ids;
  std::vector<PathLengthRange> m_cluster_ranges;
  std::vector<ClusterState> m_cluster_state;
  std::vector<double> m_cluster_importance, m_cluster_inv_share, m_scratch_weight;
  std::vector<std::array<double, 2>> m_cluster_tau;  // path length at the centroid, its spread
  std::vector<std::uint32_t> m_open_bins;
};

// The "tent" model of how a small triangle's area is distributed over path length: for a
// function linear over the triangle with sorted vertex values g0 <= g1 <= g2, the area density
// rises linearly from g0 to g1 and falls linearly to g2. It is mixed with a uniform density (the
// true range may start below g0), which keeps the estimator unbiased whatever the triangle.
[[gnu::always_inline]] inline EllipsoidalConnection::Tent::Tent(double a, double b, double c)
    : g0(a), g1(b), g2(c) {
  const double w = g2 - g0;
  r0 = g1 > g0 ? 1.0 / (w * (g1 - g0)) : 0.0;
  r1 = g2 > g1 ? 1.0 / (w * (g2 - g1)) : 0.0;
}
// Triangle i's vertices' distances to f1 and f2 and their path lengths. Inline: returned
// through memory, its 72 bytes were stored and reloaded once per modelled triangle.
inline EllipsoidalConnection::VertexDistances EllipsoidalConnection::vertex_distances(
    std::size_t i) const {
  const Triangle& tri = m_mesh.bvh.slot_triangle(m_slots[i]);
  const Vec3 &f1 = m_foci.f1, &f2 = m_foci.f2;
  VertexDistances vd;
  vd.r1 = {(tri.p0 - f1).norm(), (tri.p1 - f1).norm(), (tri.p2 - f1).norm()};
  vd.r2 = m_same_foci ? vd.r1
                      : std::array<double, 3>{(tri.p0 - f2).norm(), (tri.p1 - f2).norm(),
                                              (tri.p2 - f2).norm()};
  vd.d = {vd.r1[0] + vd.r2[0], vd.r1[1] + vd.r2[1], vd.r1[2] + vd.r2[2]};
  return vd;
}

// Called once per candidate triangle and scan point: inline (a call each was ~7 % of the
// importance loop).
inline void EllipsoidalConnection::set_importance(std::size_t i, double importance, bool fine_model,
                                                  double visible_share) {
  if (m_clustered)
    set_cluster_importance(i, importance, visible_share);
  else
    set_triangle_importance(i, importance, fine_model, visible_share);
}

inline void EllipsoidalConnection::set_triangle_importance(std::size_t i, double importance,
                                                           bool fine_model, double visible_share) {
  TriangleState& ts = m_tri[i];
  ts.importance = importance;
  ts.inv_visible_share = visible_share > 0.0 ? 1.0 / visible_share : 1.0;
  ts.fine_model = fine_model;
  // The tau model waits for build_bins, which models each triangle right before its pick
  // weights: only the ones the roulette keeps need it, and its numbers are still in cache there.
}

// 0 below g0, 1 above g2, the rising and the falling quadratic between: both pieces computed
// and chosen by selects, so tent_bins' loop over a triangle's bins has no branch that depends on
// the data (the same values as the branches' form).
[[gnu::always_inline]] inline double EllipsoidalConnection::Tent::cdf(double t) const {
  const double rise = (t - g0) * (t - g0) * r0, fall = 1.0 - (g2 - t) * (g2 - t) * r1;
  const double v = t >= g2 ? 1.0 : t < g1 ? rise : fall;
  return t <= g0 ? 0.0 : v;
}

}  // namespace ellipsis
