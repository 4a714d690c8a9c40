// render.method: ellipsoidal. Confocal ellipsoidal path connections (Pediredla et al. 2019):
// for scan point s and bin [tau0, tau1) (wall-to-wall path length, device legs subtracted), the
// vertex x of every 3-bounce path s -> x -> s of length tau lies on the sphere |x - s| = tau/2
// (the spheroid with f1 = f2 = s). The bin integral of CONVENTIONS.md,
//     I_k = int_{tau0}^{tau1} sum_j int_{arcs_j(tau)} f(x) M_j(phi) dphi dtau,
// (M = dA / (dtau dphi), geometry/ellipse_section.h) is estimated with N stratified samples:
//   1. candidates j: the triangles whose exact path-length range meets the bin. One culling-BVH
//      query per scan point covers the window of reachable bins; each triangle it returns is
//      bucketed into the bins its exact (sphere) range spans, so every bin's candidate list is
//      ready before its samples are drawn;
//   2. pick (j, tau) jointly from one stratified number: j with probability p_j (the triangle's
//      area inside the bin's shell by the "tent" model below, times the integrand at its
//      centroid, mixed with the tau-overlap length so p_j > 0 wherever the contribution can be),
//      then tau in the part of the bin inside j's range from the tent density mixed 75/25 with
//      a uniform one;
//   3. section of j at tau, a point on its arcs (uniform in angle), one visibility ray;
//   4. add f(x) V(x) M / (pdf_angle p_j pdf_tau).
// Each estimate is unbiased for I_k; nothing is spent on bins outside the scene's range.
//
// Visibility shortcuts (exact, render.visibility still true): if all triangles lie in one
// plane, no segment s -> x can be blocked (it meets the plane only at x); if the scene is a
// single closed convex object (box or sphere), x is visible iff its face's outward normal faces
// s (the segment then stays in the open half-space in front of that face, which the convex
// object does not enter; otherwise it enters the object right at x). Otherwise one Embree
// occlusion ray per sample.
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "ellipsis/geometry/arc_sampling.h"
#include "ellipsis/geometry/bvh.h"
#include "ellipsis/geometry/bvh_query.h"
#include "ellipsis/geometry/closest_point.h"
#include "ellipsis/geometry/ellipse_section.h"
#include "ellipsis/render/estimator.h"
#include "ellipsis/scene/embree_scene.h"
#include "ellipsis/scene/scene.h"

namespace ellipsis {

namespace {

enum class VisibilityMode { None, Rays, Coplanar, ConvexFacing };

// The "tent" model of how a small triangle's area is distributed over path length: for a
// function linear over the triangle with sorted vertex values g0 <= g1 <= g2, the area density
// rises linearly from g0 to g1 and falls linearly to g2. 2|x - s| is close to linear over a
// triangle small against its distance from s, so this is a cheap, good importance density for
// tau; it is mixed with a uniform density (the true range may start below g0), which keeps the
// estimator unbiased whatever the triangle.
struct Tent {
  double g0 = 0, g1 = 0, g2 = 0;
  double width() const { return g2 - g0; }
  double cdf(double t) const {
    if (t <= g0) return 0.0;
    if (t >= g2) return 1.0;
    const double w = g2 - g0;
    if (t < g1) return (t - g0) * (t - g0) / (w * (g1 - g0));
    return 1.0 - (g2 - t) * (g2 - t) / (w * (g2 - g1));
  }
  double pdf(double t) const {
    if (t < g0 || t > g2) return 0.0;
    const double w = g2 - g0;
    if (t < g1) return 2.0 * (t - g0) / (w * (g1 - g0));
    return g2 > g1 ? 2.0 * (g2 - t) / (w * (g2 - g1)) : 0.0;
  }
  double inverse(double u) const {
    const double w = g2 - g0;
    if (u * w < g1 - g0) return g0 + std::sqrt(u * w * (g1 - g0));
    return g2 - std::sqrt(std::max(0.0, 1.0 - u) * w * (g2 - g1));
  }
};

struct Candidate {
  std::uint32_t index;  // into Scratch::ids
  double lo, len;      // part of the bin inside the triangle's path-length range
  double w;            // contribution proxy
  double p;            // probability of picking it
  double cdf;          // cumulative probability up to and including it
  double tent_lo, tent_mass;  // tent CDF at lo, and its mass over [lo, lo + len]
  double beta;                // weight of the uniform component of the tau density
};

// Per-thread state, reused across scan points so the hot path does not allocate.
struct Scratch {
  explicit Scratch(const PathLengthBvh& bvh) : query(bvh) {}
  PathLengthQuery query;
  std::vector<std::uint32_t> ids;            // triangles that can reach the bin window
  std::vector<PathLengthRange> ranges;       // their exact ranges, parallel to ids
  std::vector<Tent> tents;                   // their tents, parallel to ids
  std::vector<double> base_weight;           // area x integrand proxy, parallel to ids
  std::vector<std::uint8_t> use_tent;        // whether the tent models the triangle
  std::vector<std::uint32_t> bin_start;      // CSR buckets: bin -> slice of `members`
  std::vector<std::uint32_t> members;        // indices into ids
  std::vector<Candidate> cands;
};

class EllipsoidalEstimator final : public Estimator {
 public:
  EllipsoidalEstimator(const Scene& scene, const EmbreeScene& rays, const CaptureGeometry& g,
                       const RenderConfig& config)
      : m_scene(scene),
        m_rays(rays),
        m_geometry(g),
        m_bvh(PathLengthBvh::from_mesh(scene.vertices, scene.faces)),
        m_scratch([this] { return Scratch(m_bvh); }) {
    const std::size_t n = scene.triangle_count();
    m_normal.reserve(n);
    m_centroid.reserve(n);
    m_area.reserve(n);
    m_diameter.reserve(n);
    for (std::size_t f = 0; f < n; ++f) {
      const Triangle t = scene.triangle(f);
      m_normal.push_back(t.normal());
      m_centroid.push_back(t.centroid());
      m_area.push_back(t.area());
      m_diameter.push_back(t.diameter());
    }
    const double k = g.wall_albedo / std::numbers::pi;
    m_k = k * k / std::numbers::pi;
    m_visibility = choose_visibility(config);
  }

  const char* name() const override { return "ellipsoidal"; }

  void render_point(std::size_t point, long long samples, Pcg32& rng, double* row) const override {
    if (m_scene.triangle_count() == 0) return;
    Scratch& sc = m_scratch.local();
    const Vec3& s = m_geometry.points[point];
    const Vec3& nw = m_geometry.normals[point];
    const Foci foci(s, s);
    const double offset = m_geometry.leg_offset[point];
    const double dt = m_geometry.delta_t;
    const double t0 = m_geometry.t_start - offset;  // wall-to-wall tau at the start of bin 0

    // Only the bins the scene can reach from s (exact range of the BVH root box for a sphere).
    const PathLengthRange reach = path_length_bounds_fast(s, s, m_bvh.bounds());
    const int k0 = std::max(0, int(std::floor((reach.min - t0) / dt)));
    const int k1 = std::min(m_geometry.bins - 1, int(std::floor((reach.max - t0) / dt)));
    if (k0 > k1) return;

    // One BVH query for the whole window of reachable bins, then the candidates of every bin by
    // bucketing each triangle's exact range (a triangle spans a few consecutive bins).
    sc.query.set_foci(s, s);
    sc.query.query(std::max(0.0, t0 + k0 * dt), t0 + (k1 + 1) * dt, &sc.ids);
    const int nb = k1 - k0 + 1;
    sc.bin_start.assign(nb + 1, 0);
    sc.ranges.resize(sc.ids.size());
    sc.tents.resize(sc.ids.size());
    sc.base_weight.resize(sc.ids.size());
    sc.use_tent.resize(sc.ids.size());
    auto bin_span = [&](const PathLengthRange& r, int* a, int* b) {
      *a = std::max(k0, int(std::floor((r.min - t0) / dt)));
      *b = std::min(k1, int(std::floor((r.max - t0) / dt)));
    };
    for (std::size_t i = 0; i < sc.ids.size(); ++i) {
      const Triangle& tri = m_bvh.triangle(sc.ids[i]);
      sc.ranges[i] = sphere_path_length_range(s, tri);
      std::array<double, 3> g{2 * (tri.p0 - s).norm(), 2 * (tri.p1 - s).norm(), 2 * (tri.p2 - s).norm()};
      std::sort(g.begin(), g.end());
      sc.tents[i] = {g[0], g[1], g[2]};
      const std::uint32_t id = sc.ids[i];
      const PathLengthRange& r = sc.ranges[i];
      const Tent& tent = sc.tents[i];
      // The tent fits when 2|x - s| is nearly linear over the triangle: the triangle is small
      // against its distance (the model's error is second order in that ratio) and its nearest
      // point is (near) a vertex. Other triangles keep the uniform density.
      sc.use_tent[i] = tent.width() > 1e-9 * tent.g2 && tent.g0 - r.min <= 0.1 * tent.width() &&
                       m_diameter[id] < 0.05 * r.min;
      sc.base_weight[i] = m_area[id] * proxy(id, s, nw);
      int a, b;
      bin_span(sc.ranges[i], &a, &b);
      for (int k = a; k <= b; ++k) ++sc.bin_start[k - k0 + 1];
    }
    for (int k = 0; k < nb; ++k) sc.bin_start[k + 1] += sc.bin_start[k];
    sc.members.resize(sc.bin_start[nb]);
    for (std::size_t i = 0; i < sc.ids.size(); ++i) {
      int a, b;
      bin_span(sc.ranges[i], &a, &b);
      for (int k = a; k <= b; ++k) sc.members[sc.bin_start[k - k0]++] = std::uint32_t(i);
    }
    for (int k = nb; k > 0; --k) sc.bin_start[k] = sc.bin_start[k - 1];  // undo the fill shift
    sc.bin_start[0] = 0;

    for (int k = k0; k <= k1; ++k) {
      const double tau0 = std::max(0.0, t0 + k * dt), tau1 = t0 + (k + 1) * dt;
      if (tau1 <= tau0) continue;
      const std::uint32_t m0 = sc.bin_start[k - k0], m1 = sc.bin_start[k - k0 + 1];
      if (m0 == m1) continue;
      if (!build_candidates(sc, m0, m1, tau0, tau1)) continue;
      row[k] += sample_bin(sc, foci, s, nw, samples, rng);
    }
  }

 private:
  VisibilityMode choose_visibility(const RenderConfig& config) const {
    if (!config.render.visibility) return VisibilityMode::None;
    if (!config.render.visibility_shortcuts) return VisibilityMode::Rays;
    // All triangles in one plane (relative tolerance of the scene's scale).
    const Vec3 n0 = m_normal.empty() ? Vec3::UnitZ() : m_normal[0];
    const double d0 = m_scene.triangle_count() ? n0.dot(m_scene.vertices[m_scene.faces[0][0]]) : 0;
    const double tol = 1e-9 * m_scene.scale();
    bool coplanar = true;
    for (const Vec3& v : m_scene.vertices) coplanar = coplanar && std::abs(n0.dot(v) - d0) <= tol;
    if (coplanar) return VisibilityMode::Coplanar;
    if (config.objects.size() == 1 &&
        (config.objects[0].shape == ShapeKind::Box || config.objects[0].shape == ShapeKind::Sphere))
      return VisibilityMode::ConvexFacing;
    return VisibilityMode::Rays;
  }

  // Integrand proxy for picking triangles: f at the centroid with floors on the cosines, so it
  // is positive for every candidate (the exact f is used in the estimate itself).
  double proxy(std::uint32_t id, const Vec3& s, const Vec3& nw) const {
    const Vec3 d = m_centroid[id] - s;
    const double d2 = d.squaredNorm();
    const double inv = 1.0 / std::sqrt(d2);
    const double cs = std::max(nw.dot(d) * inv, 1e-2);
    const double cx = m_normal[id].dot(d) * inv;
    return m_scene.albedo[id] * cs * cs * (cx * cx + 1e-4) / (d2 * d2);
  }

  bool build_candidates(Scratch& sc, std::uint32_t m0, std::uint32_t m1, double tau0,
                        double tau1) const {
    sc.cands.clear();
    double wsum = 0.0, lsum = 0.0;
    for (std::uint32_t m = m0; m < m1; ++m) {
      const std::uint32_t i = sc.members[m];
      const PathLengthRange& r = sc.ranges[i];
      const double lo = std::max(tau0, r.min), hi = std::min(tau1, r.max);
      const double len = hi - lo;
      if (!(len > 0.0)) continue;  // touches the bin in a single tau: no measure
      const double span = std::max(r.max - r.min, 1e-300);
      const Tent& tent = sc.tents[i];
      const bool use_tent = sc.use_tent[i];
      const double t_lo = use_tent ? tent.cdf(lo) : 0.0;
      const double mass = use_tent ? tent.cdf(hi) - t_lo : 0.0;
      // Area of the triangle inside the bin's shell, by the tent (plus a floor by overlap length).
      const double share = use_tent ? mass + 0.05 * len / span : len / span;
      const double w = sc.base_weight[i] * share;
      sc.cands.push_back({i, lo, len, w, 0.0, 0.0, t_lo, mass, mass > 0.0 ? 0.25 : 1.0});
      wsum += w;
      lsum += len;
    }
    if (sc.cands.empty()) return false;
    // Defensive mixture (Hesterberg 1995): 90 % by the contribution proxy, 10 % by overlap length.
    double cdf = 0.0;
    for (Candidate& c : sc.cands) {
      c.p = (wsum > 0 ? 0.9 * c.w / wsum : 0.0) + (wsum > 0 ? 0.1 : 1.0) * c.len / lsum;
      cdf += c.p;
      c.cdf = cdf;
    }
    for (Candidate& c : sc.cands) {
      c.cdf /= cdf;
      c.p /= cdf;
    }
    sc.cands.back().cdf = 1.0;
    return true;
  }

  bool visible(std::uint32_t id, const Vec3& s, const Vec3& x) const {
    switch (m_visibility) {
      case VisibilityMode::None:
      case VisibilityMode::Coplanar: return true;
      case VisibilityMode::ConvexFacing: return m_normal[id].dot(s - x) > 0.0;
      case VisibilityMode::Rays: return m_rays.visible(s, x);
    }
    return true;
  }

  double sample_bin(Scratch& sc, const Foci& foci, const Vec3& s, const Vec3& nw, long long n,
                    Pcg32& rng) const {
    double sum = 0.0;
    std::size_t j = 0;
    for (long long i = 0; i < n; ++i) {
      // One stratified number picks the candidate (inverse CDF) and tau inside its overlap.
      const double u = (double(i) + rng.next_double()) / double(n);
      const double u_arc = rng.next_double();
      while (j + 1 < sc.cands.size() && u >= sc.cands[j].cdf) ++j;  // u increases with i
      const Candidate& c = sc.cands[j];
      const std::uint32_t id = sc.ids[c.index];
      const Tent& tent = sc.tents[c.index];
      const double c_lo = j > 0 ? sc.cands[j - 1].cdf : 0.0;
      const double v = std::clamp((u - c_lo) / c.p, 0.0, 1.0);
      // tau from the mixture beta * uniform + (1 - beta) * tent, restricted to the overlap.
      double tau;
      if (v < c.beta) {
        tau = c.lo + (v / c.beta) * c.len;
      } else {
        const double w = (v - c.beta) / (1.0 - c.beta);
        tau = std::clamp(tent.inverse(c.tent_lo + w * c.tent_mass), c.lo, c.lo + c.len);
      }
      const double pdf_tau =
          c.beta / c.len + (c.beta < 1.0 ? (1.0 - c.beta) * tent.pdf(tau) / c.tent_mass : 0.0);
      if (!(pdf_tau > 0.0)) continue;
      EllipseSection sec;
      if (!compute_section(prepare_section(foci, m_bvh.triangle(id)), tau, &sec)) continue;
      ArcSample smp;
      if (!sample_arcs(sec, u_arc, &smp)) continue;
      const Vec3 d = smp.x - s;
      const double d2 = d.squaredNorm();
      const double cs = nw.dot(d);
      if (!(cs > 0.0) || !(d2 > 0.0)) continue;
      const double cx = m_normal[id].dot(d);
      // f = (rho_w/pi)^2 (rho/pi) cos_s^2 cos_x^2 / d^4 with cos = (n . d) / |d|.
      const double f = m_k * m_scene.albedo[id] * (cs * cs) * (cx * cx) / ((d2 * d2) * (d2 * d2));
      if (!(f > 0.0)) continue;
      if (!visible(id, s, smp.x)) continue;
      sum += f * smp.weight() / (c.p * pdf_tau);
    }
    return sum;
  }

  const Scene& m_scene;
  const EmbreeScene& m_rays;
  const CaptureGeometry& m_geometry;
  PathLengthBvh m_bvh;
  mutable tbb::enumerable_thread_specific<Scratch> m_scratch;
  std::vector<Vec3> m_normal, m_centroid;
  std::vector<double> m_area, m_diameter;
  double m_k = 0.0;
  VisibilityMode m_visibility = VisibilityMode::Rays;
};

}  // namespace

std::unique_ptr<Estimator> make_ellipsoidal_estimator(const Scene& scene, const EmbreeScene& rays,
                                                      const CaptureGeometry& geometry,
                                                      const RenderConfig& config) {
  return std::make_unique<EllipsoidalEstimator>(scene, rays, geometry, config);
}

}  // namespace ellipsis
