// render.method: ellipsoidal. Ellipsoidal path connections (Pediredla et al. 2019) for the
// 3-bounce paths l -> x -> s of every (laser spot, sensor spot) pair: for bin [tau0, tau1)
// (wall-to-wall path length, device legs subtracted) the vertex x of every path of length tau
// lies on the spheroid |x - l| + |x - s| = tau (confocal, l = s: the sphere of radius tau/2).
// The bin integral of docs/conventions.md,
//     I_k = int_{tau0}^{tau1} sum_j int_{arcs_j(tau)} f(x) V(x) M_j(phi) dphi dtau,
// is estimated with n_k stratified samples of the ellipsoidal connection with foci (l, s)
// (render/ellipsoidal_connection.h: triangle and tau choice, point on the section, its density),
// each adding f(x) V(x) inv_pdf, with f the shared throughput (render/throughput.h) and V the
// two visibility legs l -> x and x -> s. This file decides what the connection cannot know:
//   - importance of a triangle: its area x the integrand at its centroid (with floors, so it
//     is > 0 wherever the contribution can be) x the visibility guide; 0 where l and s lie on
//     opposite sides of its plane (the opaque rule makes the whole triangle contribute 0);
//   - allocation (render.allocation): a pair's samples x (its bins with signal) are split over
//     those bins, at least one each. proportional: in proportion to their importance totals W
//     (the error of a capture is dominated by its bright bins; a 2-4x lower MSE on the bunny
//     than uniform at equal time). deviation (the default): in proportion to an estimate of
//     each bin's standard deviation, W sqrt((1 - v) / v + kSampleRelVariance), with v the share
//     of W the visibility guide expects unoccluded: a bin whose samples are partly occluded
//     has a relative variance of about (1 - v) / v from visibility alone (Neyman allocation:
//     n_k proportional to sigma_k minimises the sum of the bins' variances), raised to
//     kTailExponent < 1, which moves samples from the brightest bins to the dim ones whose
//     relative errors make the speckle (docs/rendering.md, "Sample allocation");
//   - clusters (render.cluster_above): on large meshes a cluster of triangles is chosen first, by
//     its representative triangle's importance (its cosines at the cluster's normal cone) for its
//     whole area, and its triangles are set up when a sample first picks it
//     (ellipsoidal_connection.h, "Two-level choice");
//   - the visibility guide (render.guide_rays, visibility_guide.h): rays from coarse lattices of
//     laser and sensor spots to every triangle's centroid scale the importance, floored at 5 %
//     (50 % where a nearby anchor sees it), so hidden triangles are rarely picked (each sample's
//     visibility is still its own rays). On a clustered mesh whose triangles are too many for a
//     useful guide of their own, the rays go to the clusters' representatives only, and a
//     triangle takes its cluster's weights (kMinGuideAnchors).
// Each estimate is unbiased for I_k; nothing is spent on bins outside the scene's range.
//
// Visibility shortcuts (exact, render.visibility still true): if all triangles lie in one
// plane, no segment from a wall spot to x can be blocked (it meets the plane only at x); if the
// scene is a single closed convex object (box or sphere), x is visible from a wall spot iff its
// face's outward normal faces it (the segment then stays in the open half-space in front of that
// face, which the convex object does not enter; otherwise it enters the object right at x).
// Otherwise one Embree occlusion ray per leg, and one in all where l = s (the legs coincide),
// traced per pair in coherent streams (render/visibility_batch.h).
// Back faces of solids (exact as well, the same switch): a face of a closed, consistently
// oriented component (scene/closed_solids.h) is occluded from every wall spot behind its plane,
// so the connection's query skips it for the pair (Culling::BackFaces) before its exact range:
// about half of a closed mesh's triangles, whose setup and samples (always occluded) are saved.
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>

#include "ellipsis/core/spread_subset.h"
#include "ellipsis/geometry/bvh.h"
#include "ellipsis/render/ellipsoidal_connection.h"
#include "ellipsis/render/ellipsoidal_options.h"
#include "ellipsis/render/ellipsoidal_paths.h"
#include "ellipsis/render/estimator.h"
#include "ellipsis/render/interreflection.h"
#include "ellipsis/render/throughput.h"
#include "ellipsis/render/visibility_batch.h"
#include "ellipsis/render/visibility_guide.h"
#include "ellipsis/scene/closed_solids.h"
#include "ellipsis/scene/embree_scene.h"
#include "ellipsis/scene/scene.h"

namespace ellipsis {

namespace {

enum class VisibilityMode { None, Rays, Coplanar, ConvexFacing };

// The relative variance of one sample where nothing is occluded, in the deviation allocation:
// above what the bunny's bright bins show (~0.01), because v is itself a coarse guess. With the
// tau sampler alone 0.3 beat 0.1 and 0.02 (which moved too many samples into bins the guide
// wrongly thinks half hidden); with the strips (render.strips), whose samples vary less, 0.1
// (64x64 bunny, against the reference: 1 sample 2.879 -> 2.873 %, 6 samples 0.852 -> 0.845 %, 16
// samples 0.490 -> 0.472 %; 0.05: 2.922, 0.843, 0.485 %; 0.6 at 6 samples: 0.882 %).
constexpr double kSampleRelVariance = 0.1;
// v is floored there: a bin the guide thinks all but hidden gets at most ~30 x its share.
constexpr double kMinVisibleShare = 1e-3;
// The deviation allocation's samples go as sigma^kTailExponent: the exponent 1 (Neyman) is
// best for the capture's rel L2, and leaves a pair's dim bins (1-5 % of its peak) at ~7 % error
// where its bright ones are at 1 %. On the bunny (2 seeds against the reference, sampler
// revision 10's weights), rel L2 / 99.9th-percentile bin / worst bin at 8 and 16 samples:
// exponent 1: 1.24 / 30 / 141 % and 0.80 / 18 / 230 %; 0.85: 1.26 / 24 / 105 % and
// 0.79 / 15 / 39 %; 0.75: 1.30 / 21 / 106 % and 0.81 / 13 / 117 %; 2 % more time at 0.85. On a
// single pair whose signal is one bright patch (CaptureModesHardCases "tip", 24 seeds) 0.85
// costs 12 % of rel L2, 0.75 35 %.
constexpr double kTailExponent = 0.85;

// A cluster's cosine product is the area-weighted mean over its triangles from its normal
// moment, floored at this share of the product at its normal cone's best-facing normal (an
// upper bound of every triangle's): the mean is exact where every term is >= 0, and the floor
// caps what a cluster whose terms cancel (l and s on opposite sides of some of its triangles)
// can lose. On the 940,544-triangle bunny (16 x 16, 8 samples, 2 seeds against its 2 x 256
// reference) rel L2 3.26 % with the cone's product alone, 2.44 % with the mean (floor 0.03 or
// 0.1; 0.3: 2.49 %), 2.49 % with the exact sum of the triangles' importances, at the same time;
// the one-level choice on that mesh 1.70 % in 4.8x the time.
constexpr double kConeShare = 0.1;

// render.pair_allocation: a pair's samples per bin stay within these shares of render.samples
// (a pair whose guess is far off still gets a fair share), and the reference is the mean over
// one pair in kPairProbeShare, between kMinPairProbes and kMaxPairProbes, spread over the
// capture (64 on a 64 x 64 scan: 1.6 % of a pass's setups).
constexpr double kPairShareMin = 0.25, kPairShareMax = 4.0;
constexpr std::size_t kPairProbeShare = 16, kMinPairProbes = 8, kMaxPairProbes = 64;

// A clustered mesh's guide per triangle is built only where render.guide_rays gives it at least
// this many anchors (a 4 x 4 lattice), or every spot of a smaller grid. Below, it says next to
// nothing: on the 940,544-triangle bunny (16x16 scan) 1.5e6 rays left the grid's four corners as
// its only anchors (3.8e6 rays). Its triangles then take their cluster's weights (a cluster, at
// most ConnectionMesh::kClusterTriangles triangles, is a patch millimetres across there, seen or
// hidden nearly as one), and the clusters' guide gets kClusterGuideRays x render.guide_rays. On
// that bunny at 4 samples: rel L2 2.88 % -> 2.83 % with the clusters' weights at 1x (scene 3.3 ->
// 2.7 s), 2.71 % at 3.5x (5.3e6 rays, a 9 x 9 lattice; scene 3.0 s); a guide per triangle of 5e7
// rays gave 2.64 % in a 12.4 s scene. Where the triangles are large (the 3674-triangle bunny
// forced into clusters of 16, each several centimetres across), their own guide is the better
// one: cluster weights there made some visible triangles' picks 5x too rare.
constexpr std::size_t kMinGuideAnchors = 16;
constexpr double kClusterGuideRays = 3.5;

// Latin-hypercube pairing of a bin's arc numbers, up to this many samples per bin (beyond,
// plain uniform numbers, so the per-thread memory stays bounded).
constexpr long long kMaxArcStrata = 1 << 14;

// A pair's occlusion rays go to Embree as packets, ordered along a Morton curve of their end
// points, from this many samples per bin on; below, its single-ray stream is faster
// (VisibilityBatch::set_coherent). On the bunny, the two ways timed on the same batches: packets
// 1.85x the single rays' time at 1 sample per bin, 1.26x at 8, 1.03x at 24, 1.00x at 32, 0.93x at
// 48, 0.91x at 64 (docs/bench.md, "Occlusion rays").
constexpr double kCoherentSamplesPerBin = 32.0;

// Per-thread state, reused across pairs so the hot path does not allocate.
struct Scratch {
  explicit Scratch(const ConnectionMesh& mesh) : connection(mesh) {}
  EllipsoidalConnection connection;
  std::vector<std::uint32_t> arc_strata;
  VisibilityBatch batch;          // the pair's samples waiting for their occlusion rays
  std::vector<double> weights;    // a pair's allocation weights per bin (from its first bin),
  std::vector<double> bin_sum;    // its sums
  std::vector<long long> counts;  // and its samples
};

class EllipsoidalEstimator final : public Estimator {
 public:
  explicit EllipsoidalEstimator(const EstimatorInputs& in)
      : EllipsoidalEstimator(in.scene, in.rays, in.geometry, in.config) {
    // Orders above 3 (render.max_bounces): render/ellipsoidal_paths.h; null with max_bounces 3.
    m_paths = make_ellipsoidal_paths(in, m_mesh);
    m_min_order = in.config.render.min_order;
    m_orders = std::size_t(in.config.render.orders());
    // After the guides and the orders: the reference of render.pair_allocation.
    if (m_pair_allocation && m_allocation != EllipsoidalOptions::Allocation::Uniform &&
        m_min_order <= 3)
      m_weight_per_bin = mean_weight_per_bin();
  }

  EllipsoidalEstimator(const Scene& scene, const EmbreeScene& rays, const CaptureGeometry& g,
                       const RenderConfig& config)
      : m_scene(scene),
        m_rays(rays),
        m_geometry(g),
        m_bvh(PathLengthBvh::from_mesh(scene.vertices, scene.faces)),
        m_mesh(m_bvh, back_face_sides(scene, config)),
        m_scratch([this] { return Scratch(m_mesh); }) {
    const std::size_t n = scene.triangle_count();
    m_normal.reserve(n);
    m_centroid.reserve(n);
    for (std::size_t f = 0; f < n; ++f) {
      const Triangle t = scene.triangle(f);
      m_normal.push_back(t.normal());
      m_centroid.push_back(t.centroid());
    }
    m_visibility = choose_visibility(config);
    m_allocation = ellipsoidal_options(config).allocation;
    m_clustered = (long long)n > ellipsoidal_options(config).cluster_above;
    m_pair_allocation = ellipsoidal_options(config).pair_allocation;
    m_roulette = m_clustered ? 0.0 : ellipsoidal_options(config).roulette;
    m_mesh.strips = ellipsoidal_options(config).strips;
    // The guides are built from rays whenever occlusion is possible, also under the convex
    // shortcut, so the shortcuts change no random decision (tests compare them sample for
    // sample). A planar scene needs none: every centroid is visible, the weights would all be 1.
    const long long guide_rays = ellipsoidal_options(config).guide_rays;
    const bool guided = m_visibility != VisibilityMode::None && !coplanar_scene() && guide_rays > 0;
    const auto fine_enough = [&](const SpotGrid& grid) {
      const std::size_t spots = std::size_t(grid.nx) * std::size_t(grid.ny);
      return VisibilityGuide::anchors(grid, n, double(guide_rays)) >=
             std::min(spots, kMinGuideAnchors);
    };
    const bool by_triangle =
        guided && (!m_clustered || (fine_enough(g.sensors) &&
                                    (g.mode == CaptureMode::Confocal || fine_enough(g.lasers))));
    if (by_triangle) {
      const double budget = double(guide_rays);
      m_sensor_guide = VisibilityGuide(rays, g.sensors, m_centroid, m_mesh.diameter, budget);
      if (g.mode != CaptureMode::Confocal)
        m_laser_guide = VisibilityGuide(rays, g.lasers, m_centroid, m_mesh.diameter, budget);
    }
    gather_slot_order();
    if (m_clustered) {
      const double scale = guided && !by_triangle ? kClusterGuideRays : 1.0;
      gather_representatives(guided ? scale * double(guide_rays) : 0.0);
    }
    if (guided && !by_triangle) {  // kMinGuideAnchors: the triangles take their cluster's weights
      m_slot_cluster.assign(m_mesh.bvh.size(), 0);
      for (std::uint32_t c = 0; c < m_mesh.clusters.size(); ++c) {
        const ConnectionMesh::Cluster& cl = m_mesh.clusters[c];
        std::fill(m_slot_cluster.begin() + cl.slot_begin, m_slot_cluster.begin() + cl.slot_end, c);
      }
    }
  }

  const char* name() const override { return "ellipsoidal"; }

  // The closed solids' sides for Culling::BackFaces where its premises hold (occlusion is
  // simulated, shortcuts are on); empty (no face culled) otherwise.
  static std::vector<std::int8_t> back_face_sides(const Scene& scene, const RenderConfig& config) {
    if (!config.render.visibility || !ellipsoidal_options(config).visibility_shortcuts) return {};
    return closed_solid_sides(scene);
  }

  void render_block(const PairBlock& block, long long samples, const RandomStreams& streams,
                    double* rows) const override {
    // Pair j's row holds its orders min..max (estimator.h); one order: the plain row.
    const std::size_t stride = m_orders * std::size_t(m_geometry.bins);
    for (std::size_t j = 0; j < block.count; ++j) {
      double* row = rows + j * stride;
      if (m_min_order <= 3) {
        Pcg32 rng = streams.for_pair(block.first_pair + j);
        Pcg32 choice = streams.for_choice(block.first_pair + j);
        render_pair(block.first_pair + j, samples, rng, choice, row);
      }
      if (m_paths) m_paths->render_pair(block.first_pair + j, samples, streams, row);
    }
  }

 private:
  // Builds the connection's choice for `pair` into conn; false when its scene reaches no bin.
  // roulette_share, roulette_u: EllipsoidalConnection::set_roulette's (0: off).
  bool setup_pair(EllipsoidalConnection& conn, std::size_t pair, double roulette_share = 0.0,
                  double roulette_u = 0.0) const {
    if (m_scene.triangle_count() == 0) return false;
    const std::size_t li = m_geometry.laser_of_pair(pair), si = m_geometry.sensor_of_pair(pair);
    const WallSpot& l = m_geometry.lasers.spots[li];
    const WallSpot& s = m_geometry.sensors.spots[si];
    const bool one_leg = l.p == s.p;
    const double dt = m_geometry.delta_t;
    const double t0 = m_geometry.t_start - m_geometry.leg_offset(pair);  // tau at bin 0's start

    // Only the bins the scene can reach from (l, s) (cheap bounds of the BVH root box).
    const PathLengthRange reach = path_length_bounds_fast(l.p, s.p, m_bvh.bounds());
    const int k0 = std::max(0, int(std::floor((reach.min - t0) / dt)));
    const int k1 = std::min(m_geometry.bins - 1, int(std::floor((reach.max - t0) / dt)));
    if (k0 > k1) return false;

    // By value: the two-level choice keeps it to open clusters while the pair is sampled, after
    // this function has returned (l and s are the capture geometry's spots).
    // A triangle's importance, by its BVH leaf slot (the connection's order: its reads then run
    // through the slot-ordered copies in order).
    const auto importance_of = [this, li, si, one_leg, &l, &s](std::uint32_t slot) {
      // Its cluster's guide weights where its own guide would be too coarse (kMinGuideAnchors).
      const bool by_cluster = !m_slot_cluster.empty();
      const std::uint32_t c = by_cluster ? m_slot_cluster[slot] : 0;
      const double ws =
          by_cluster ? m_cluster_sensor_guide.weight(si, c) : m_sensor_guide.weight(si, slot);
      const double wl = one_leg ? 1.0
                        : by_cluster
                            ? m_cluster_laser_guide.weight(li, c)
                            : (m_laser_guide.empty() ? 1.0 : m_laser_guide.weight(li, slot));
      // At the guide's floor (hidden from the four anchors of a grid, or nearly): picked at a
      // fifth of the weight and its samples mostly occluded, so the cheap uniform tau model
      // will do (still p > 0: unbiased).
      const bool fine = ws > VisibilityGuide::kFloor && wl > VisibilityGuide::kFloor;
      const Vec3& n = m_mesh.slot_normal[slot];
      const auto cosines = [&n](const Vec3& dl, double il, const Vec3& ds, double is) {
        return n.dot(dl) * il * (n.dot(ds) * is);
      };
      const double p = proxy(m_slot_centroid[slot], m_slot_albedo[slot], l, s, cosines);
      return TriangleImportance{m_mesh.slot_area[slot] * p * ws * wl, fine, ws * wl};
    };
    // A cluster's importance, for its whole area: its representative's centroid, albedo and
    // guide weights, read from cluster-ordered copies, and the area-weighted mean of its
    // triangles' cosine products from its normal moment (ConnectionMesh::Cluster), floored at
    // kConeShare of the product at the best-facing normal of its normal cone.
    const auto cluster_importance_of = [this, si, li, one_leg, &l, &s](std::uint32_t c) {
      const Representative& r = m_representatives[c];
      const double ws = m_cluster_sensor_guide.weight(si, c);
      const double wl = one_leg ? 1.0 : m_cluster_laser_guide.weight(li, c);  // 1 without a guide
      const auto facing = [&r](const Vec3& d, double inv_len) {
        const double a = std::min(1.0, std::abs(r.normal.dot(d)) * inv_len);
        if (r.cone_cos <= a) return 1.0;  // the direction is inside the cone (or its mirror)
        return a * r.cone_cos + std::sqrt(1.0 - a * a) * r.cone_sin;
      };
      const auto cosines = [&r, &facing](const Vec3& dl, double il, const Vec3& ds, double is) {
        const double mean =
            std::abs(dl.dot(r.normal_moment.cast<double>() * ds)) * il * is / r.area;
        return std::max(mean, kConeShare * facing(dl, il) * facing(ds, is));
      };
      return TriangleImportance{r.area * proxy(r.centroid, r.albedo, l, s, cosines) * ws * wl, true,
                                ws * wl};
    };
    build_choice(conn, l, s, t0, dt, k0, k1, importance_of, cluster_importance_of, roulette_share,
                 roulette_u);
    return true;
  }

  // What a triangle's importance reads, in the BVH's leaf order (ConnectionMesh): centroids,
  // albedos, and the guides (the same weights bit for bit, VisibilityGuide::subset).
  void gather_slot_order() {
    const std::vector<std::uint32_t>& order = m_bvh.order();
    m_slot_centroid.reserve(order.size());
    m_slot_albedo.reserve(order.size());
    for (const std::uint32_t id : order) {
      m_slot_centroid.push_back(m_centroid[id]);
      m_slot_albedo.push_back(m_scene.albedo[id]);
    }
    m_sensor_guide = m_sensor_guide.subset(order);
    m_laser_guide = m_laser_guide.subset(order);
  }

  // The clusters' representatives (ConnectionMesh::Cluster) and the guides restricted to them,
  // in cluster order: a pair's setup reads one of each per cluster, in order.
  void gather_representatives(double guide_rays) {
    std::vector<Vec3> centroids;
    std::vector<double> diameters;
    for (const ConnectionMesh::Cluster& cl : m_mesh.clusters) {
      const std::uint32_t id = cl.representative;
      centroids.push_back(m_centroid[id]);
      diameters.push_back(m_mesh.diameter[id]);
      m_representatives.push_back({m_centroid[id], cl.normal, cl.cone_cos, cl.cone_sin,
                                   cl.normal_moment, m_scene.albedo[id], cl.area});
    }
    if (!(guide_rays > 0.0)) return;
    // The clusters' guides, the only ones of a clustered mesh (kClusterGuideRays): rays to the
    // representatives' centroids from their own lattice (a 16th of the targets: ~16x the
    // anchors of a guide per triangle at the same budget). (Counting a cluster visible where any
    // of its triangles is, instead of its representative, made a 940,544-triangle bunny's error
    // 2 % larger at 8 samples.)
    m_cluster_sensor_guide =
        VisibilityGuide(m_rays, m_geometry.sensors, centroids, diameters, guide_rays);
    if (m_geometry.mode != CaptureMode::Confocal)
      m_cluster_laser_guide =
          VisibilityGuide(m_rays, m_geometry.lasers, centroids, diameters, guide_rays);
  }

  // The allocation weights of the pair conn was set up for, per bin from its first, into
  // `weights`; the bins with a weight, and their sum.
  void allocation_totals(const EllipsoidalConnection& conn, std::vector<double>* weights,
                         int* active, double* wtotal) const {
    *active = 0;
    *wtotal = 0.0;
    weights->clear();
    for (int k = conn.first_bin(); k <= conn.last_bin(); ++k) {
      const double w = allocation_weight(conn, k);
      weights->push_back(w);
      if (!(w > 0.0)) continue;
      ++*active;
      *wtotal += w;
    }
  }

  // rng: the pair's samples; choice: its choice's own decisions (RandomStreams::for_choice).
  void render_pair(std::size_t pair, long long samples, Pcg32& rng, Pcg32& choice,
                   double* row) const {
    Scratch& sc = m_scratch.local();
    EllipsoidalConnection& conn = sc.connection;
    // render.roulette over the pass's samples per bin: its added variance, which the bin's
    // samples do not average, stays a small share of theirs (docs/rendering.md, "Roulette").
    const double roulette_share = m_roulette / double(std::max(samples, 1LL));
    const double roulette_u = roulette_share > 0.0 ? choice.next_double() : 0.0;
    if (!setup_pair(conn, pair, roulette_share, roulette_u)) return;
    const WallSpot& l = m_geometry.lasers.spots[m_geometry.laser_of_pair(pair)];
    const WallSpot& s = m_geometry.sensors.spots[m_geometry.sensor_of_pair(pair)];
    const bool one_leg = l.p == s.p;

    // Samples: `samples` per bin on average, allocated by render.allocation (every bin with
    // signal keeps at least one sample, so each stays unbiased); with render.pair_allocation
    // the pair's total follows its estimated deviation against the scan's mean (Neyman across
    // pairs), between kPairShareMin and kPairShareMax of `samples` per bin and at least one
    // (so at samples = 1 the mean is above one: the bunny's pass costs 5 % more, for 9.7 % ->
    // 6.3 % rel L2).
    int active = 0;
    double wtotal = 0.0;
    allocation_totals(conn, &sc.weights, &active, &wtotal);
    if (active == 0) return;
    const bool allocating = m_allocation != EllipsoidalOptions::Allocation::Uniform && wtotal > 0.0;
    double per_bin = double(samples);
    if (allocating && m_weight_per_bin > 0.0)
      per_bin = std::clamp(double(samples) * wtotal / (double(active) * m_weight_per_bin),
                           std::max(1.0, kPairShareMin * double(samples)),
                           kPairShareMax * double(samples));
    // At one sample per bin only a pair given more than that has samples to move (the others
    // keep one per bin: uniform).
    const bool proportional = allocating && (samples > 1 || per_bin > 1.0);
    sc.batch.set_coherent(per_bin >= kCoherentSamplesPerBin);
    const double spare = (per_bin - 1.0) * double(active);  // beyond one per active bin
    double carry = 0.0;
    const int k0 = conn.first_bin();
    sc.bin_sum.assign(std::size_t(conn.last_bin() - k0 + 1), 0.0);
    sc.batch.clear();
    std::vector<long long>& counts = sc.counts;
    counts.assign(sc.bin_sum.size(), 0);
    for (int k = k0; k <= conn.last_bin(); ++k) {
      const double w = sc.weights[std::size_t(k - k0)];
      if (!(w > 0.0)) continue;
      long long n = samples;
      if (proportional) {
        // Systematic rounding of the proportional share: deterministic, totals preserved.
        const double want = spare * w / wtotal + carry;
        const long long extra = (long long)std::floor(want + 0.5);
        carry = want - double(extra);
        n = 1 + extra;
      }
      counts[std::size_t(k - k0)] = n;
      sample_bin(sc, k, l, s, one_leg, n, rng);
    }
    sc.batch.resolve(m_rays, l.p, s.p, one_leg, sc.bin_sum.data());
    for (int k = k0; k <= conn.last_bin(); ++k) {
      const long long n = counts[std::size_t(k - k0)];
      if (n > 0) row[k] += double(samples) / double(n) * sc.bin_sum[std::size_t(k - k0)];
    }
  }

  // render.pair_allocation's reference: the mean allocation weight per reachable bin over a
  // spread subset of the pairs (core/spread_subset.h), built like a pass's setups; 0 (off) when
  // none reaches a bin.
  double mean_weight_per_bin() const {
    const std::size_t pairs = m_geometry.pairs();
    const std::size_t n =
        std::clamp<std::size_t>(pairs / kPairProbeShare, kMinPairProbes, kMaxPairProbes);
    EllipsoidalConnection conn(m_mesh);
    double weight = 0.0;
    long long bins = 0;
    std::vector<double> weights;
    for (const std::size_t pair : spread_subset(pairs, n)) {
      if (!setup_pair(conn, pair)) continue;
      int active = 0;
      double wtotal = 0.0;
      allocation_totals(conn, &weights, &active, &wtotal);
      weight += wtotal;
      bins += active;
    }
    return bins > 0 ? weight / double(bins) : 0.0;
  }

  // The connection's choice for the pair (l, s): its triangles (or clusters, above
  // render.cluster_above) and their weights in every bin of k0..k1.
  template <class ImportanceOf, class ClusterImportanceOf>
  void build_choice(EllipsoidalConnection& conn, const WallSpot& l, const WallSpot& s, double t0,
                    double dt, int k0, int k1, const ImportanceOf& importance_of,
                    const ClusterImportanceOf& cluster_importance_of, double roulette_share,
                    double roulette_u) const {
    // The opaque rule holds for the whole plane: l and s on opposite sides, no contribution;
    // neither has a closed solid's face with l or s behind it (the back-face rule above; its
    // sides are all 0 where it is off). Tested in the query, before the exact range: the
    // candidates and their order are the same as when such triangles got importance 0.
    if (m_clustered) {
      const std::size_t nc =
          conn.query_clusters(l.p, s.p, t0, dt, k0, k1, Culling::BackFaces, importance_of);
      for (std::size_t i = 0; i < nc; ++i) {
        const TriangleImportance r = cluster_importance_of(conn.cluster(i));
        conn.set_importance(i, r.importance, true, r.visible_share);
      }
    } else {
      const std::size_t nt = conn.query(l.p, s.p, t0, dt, k0, k1, Culling::BackFaces);
      conn.set_roulette(roulette_share, roulette_u);
      for (std::size_t i = 0; i < nt; ++i) {
        const TriangleImportance r = importance_of(conn.slot(i));
        conn.set_importance(i, r.importance, r.fine_model, r.visible_share);
      }
    }
    conn.build();
  }

  // Bin k's share of the samples (render.allocation); > 0 exactly where bin k has candidates.
  double allocation_weight(const EllipsoidalConnection& conn, int k) const {
    const double w = conn.bin_weight(k);
    if (m_allocation != EllipsoidalOptions::Allocation::Deviation || !(w > 0.0)) return w;
    const double v = std::max(conn.bin_visible_share(k), kMinVisibleShare);
    return std::pow(w * std::sqrt((1.0 - v) / v + kSampleRelVariance), kTailExponent);
  }

  // Bin k's n samples, their f x inv_pdf summed into sc.bin_sum in sample order: at once where
  // visibility needs no ray, else through sc.batch.
  void sample_bin(Scratch& sc, int k, const WallSpot& l, const WallSpot& s, bool one_leg,
                  long long n, Pcg32& rng) const {
    const bool lhs = n <= kMaxArcStrata;
    if (lhs) {
      sc.arc_strata.resize(std::size_t(n));
      for (long long i = 0; i < n; ++i) sc.arc_strata[i] = std::uint32_t(i);
      for (long long i = n - 1; i > 0; --i)
        std::swap(sc.arc_strata[i], sc.arc_strata[rng.next_u32() % std::uint32_t(i + 1)]);
    }
    for (long long i = 0; i < n; ++i) {
      // One stratified number picks the triangle and tau; the arc numbers are stratified too.
      const double u = (double(i) + rng.next_double()) / double(n);
      const double u_arc =
          lhs ? (double(sc.arc_strata[i]) + rng.next_double()) / double(n) : rng.next_double();
      ConnectionSample cs;
      if (!sc.connection.sample(k, u, u_arc, &cs)) continue;
      const HiddenPoint x{cs.x, m_normal[cs.triangle], m_scene.albedo[cs.triangle]};
      const double f = three_bounce_throughput(l, x, s, m_geometry.wall_albedo);
      if (!(f > 0.0)) continue;
      const int bin = k - sc.connection.first_bin();
      if (m_visibility == VisibilityMode::Rays) {
        if (sc.batch.add(bin, x.p, f * cs.inv_pdf))
          sc.batch.resolve(m_rays, l.p, s.p, one_leg, sc.bin_sum.data());
      } else if (visible(cs.triangle, l.p, x.p, s.p, one_leg)) {
        sc.bin_sum[std::size_t(bin)] += f * cs.inv_pdf;
      }
    }
  }

  // All triangles in one plane (render/interreflection.h).
  bool coplanar_scene() const { return ellipsis::coplanar_scene(m_scene); }

  VisibilityMode choose_visibility(const RenderConfig& config) const {
    if (!config.render.visibility) return VisibilityMode::None;
    if (!ellipsoidal_options(config).visibility_shortcuts) return VisibilityMode::Rays;
    if (coplanar_scene()) return VisibilityMode::Coplanar;
    if (config.objects.size() == 1 &&
        (config.objects[0].shape == ShapeKind::Box || config.objects[0].shape == ShapeKind::Sphere))
      return VisibilityMode::ConvexFacing;
    return VisibilityMode::Rays;
  }

  // Integrand proxy for picking triangles: f at the centroid with floors on the cosines, so it
  // is positive for every candidate on the right side (the exact f is used in the estimate).
  // (A triangle's centroid and albedo; cosines(dl, 1 / |dl|, ds, 1 / |ds|) the product of the
  // cosines of its normal with dl and ds.)
  template <class Cosines>
  static double proxy(const Vec3& centroid, double albedo, const WallSpot& l, const WallSpot& s,
                      const Cosines& cosines) {
    const Vec3 dl = centroid - l.p, ds = centroid - s.p;
    const double dl2 = dl.squaredNorm(), ds2 = l.p == s.p ? dl2 : ds.squaredNorm();
    const double il = 1.0 / std::sqrt(dl2), is = l.p == s.p ? il : 1.0 / std::sqrt(ds2);
    const double cl = std::max(l.n.dot(dl) * il, 1e-2), cs = std::max(s.n.dot(ds) * is, 1e-2);
    return albedo * cl * cs * (std::abs(cosines(dl, il, ds, is)) + 1e-4) / (dl2 * ds2);
  }

  // V(l, x) V(x, s), each leg skipped where it is provably free.
  bool visible(std::uint32_t id, const Vec3& l, const Vec3& x, const Vec3& s, bool one_leg) const {
    switch (m_visibility) {
      case VisibilityMode::None:
      case VisibilityMode::Coplanar:
        return true;
      case VisibilityMode::ConvexFacing:
        return m_normal[id].dot(l - x) > 0.0 && m_normal[id].dot(s - x) > 0.0;
      case VisibilityMode::Rays:
        return m_rays.visible(s, x) && (one_leg || m_rays.visible(l, x));
    }
    return true;
  }

  const Scene& m_scene;
  const EmbreeScene& m_rays;
  const CaptureGeometry& m_geometry;
  PathLengthBvh m_bvh;
  ConnectionMesh m_mesh;
  // Each BVH leaf slot's cluster, where the triangles take their cluster's guide weights
  // (kMinGuideAnchors); empty otherwise.
  std::vector<std::uint32_t> m_slot_cluster;
  mutable tbb::enumerable_thread_specific<Scratch> m_scratch;
  std::vector<Vec3> m_normal, m_centroid;  // by original id
  std::vector<Vec3> m_slot_centroid;       // in the BVH's leaf order (gather_slot_order)
  std::vector<double> m_slot_albedo;
  EllipsoidalOptions::Allocation m_allocation = EllipsoidalOptions::Allocation::Deviation;
  bool m_clustered = false;       // render.cluster_above: the two-level choice
  bool m_pair_allocation = true;  // render.pair_allocation
  double m_roulette = 0.0;        // render.roulette (0 with clusters)
  double m_weight_per_bin = 0.0;  // its reference (0: off)
  // In the BVH's leaf order; the laser guide only for l != s.
  VisibilityGuide m_sensor_guide, m_laser_guide;
  // Clusters (m_clustered): each one's representative triangle and normal cone, and the guides
  // restricted to the representatives in cluster order (VisibilityGuide::subset).
  struct Representative {
    Vec3 centroid;
    Vec3 normal;                    // the cluster's normal cone: its axis,
    double cone_cos, cone_sin;      // the cosine and sine of its half-angle
    Eigen::Matrix3f normal_moment;  // sum of area x n n^T
    double albedo;                  // the representative's
    double area;                    // the cluster's
  };
  std::vector<Representative> m_representatives;
  VisibilityGuide m_cluster_sensor_guide, m_cluster_laser_guide;
  VisibilityMode m_visibility = VisibilityMode::Rays;
  std::unique_ptr<LongerPaths> m_paths;
  int m_min_order = 3;
  std::size_t m_orders = 1;
};

const EstimatorRegistrar registrar{
    "ellipsoidal", "ellipsoidal path connections: every sample lands exactly in its time bin",
    [](const EstimatorInputs& in) -> std::unique_ptr<Estimator> {
      return std::make_unique<EllipsoidalEstimator>(in);
    }};

}  // namespace
}  // namespace ellipsis
