// Orders above 3 of the ellipsoidal estimator: prefix/suffix walks, ellipsoidal connections and
// their balance-heuristic weights (render/ellipsoidal_paths.h).
#include "ellipsis/render/ellipsoidal_paths.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "ellipsis/geometry/path_length.h"
#include "ellipsis/render/interreflection.h"
#include "ellipsis/render/path_walk.h"
#include "ellipsis/render/throughput.h"
#include "ellipsis/scene/embree_scene.h"
#include "ellipsis/scene/scene.h"

namespace ellipsis {

namespace {

// Highest order the config accepts (render.max_bounces <= 16): vertices per path.
constexpr int kMaxVertices = 16;
// Extension streams per pair sample: 0 the prefix walk, 1 the suffix walk, 2 + n the
// connections of order n (n <= 16).
constexpr std::uint64_t kStreamsPerSample = 2 + kMaxVertices + 1;
// Directions this close to a surface's tangent plane carry no light (as in path_walk.cpp).
constexpr double kGrazingCosine = 1e-12;
// A focus or triangle vertex this close to a plane (relative to the scene scale) lies in it:
// every point of the triangle then sees the focus at cosine ~0 and contributes nothing.
constexpr double kPlaneTolerance = 1e-9;
// Floors of the importance proxy (as the order-3 proxy in ellipsoidal.cpp): positive for every
// triangle that can contribute.
constexpr double kCosineFloor = 1e-2, kProductFloor = 1e-4;

// A walk from a wall spot: v[0] the spot, v[1..count-1] the vertices it reached.
struct Walk {
  std::array<PathVertex, kMaxVertices> v;
  std::array<std::uint32_t, kMaxVertices> face{};
  int count = 1;
};

// The first vertex of a walk from a wall spot, drawn on the hidden scene by area: triangle f
// with probability w_f / W (w_f = its area x the segment factor to the spot at its centroid,
// with floors, x its albedo), then uniformly on it, so p_A = w_f / (W area_f) on all of f.
// Unlike a cosine-weighted ray, no draw leaves the scene.
struct SpotTable {
  std::vector<double> cdf;       // running sums of w_f / W
  std::vector<double> density;   // p_A on triangle f
};

// One path l = v[0] -> ... -> v[n-1] = s and what its strategies' densities need.
struct Path {
  std::array<PathVertex, kMaxVertices> v;
  std::array<std::uint32_t, kMaxVertices> face{};
  int n = 0;
  // along[i]: length from v[0] to v[i]; fwd[i] (bwd[i]): area density of v[i] as a step of a
  // walk from l (from s); prefix[c] = prod_{i<=c} fwd[i], suffix[c] = prod_{i>=c} bwd[i].
  std::array<double, kMaxVertices> along{}, fwd{}, bwd{}, prefix{}, suffix{};
  const SpotTable* laser_table = nullptr;   // the first vertex's density from l
  const SpotTable* sensor_table = nullptr;  // and from s
};

struct Scratch {
  explicit Scratch(const ConnectionMesh& mesh) : sample(mesh), eval(mesh) {}
  EllipsoidalConnection sample, eval;  // the one being sampled, and one to evaluate pdfs
  Walk from_laser, from_sensor;
  Path path;
  SpotTable laser_table, sensor_table;
};

// Area density of the walk step cur -> next (reached cur from prev; prev null: cur is the wall
// spot the walk starts from): cosine-weighted direction on the side of cur facing prev, times
// |cos_next| / d^2. 0 where the walk cannot make that step (the opaque rule at cur).
double step_pdf(const PathVertex* prev, const PathVertex& cur, const PathVertex& next) {
  if (prev && !reflects(cur, prev->p, next.p)) return 0.0;
  const double d2 = (next.p - cur.p).squaredNorm();
  if (!(d2 > 0.0)) return 0.0;
  const double d = std::sqrt(d2);
  const double cos_cur = vertex_cosine(cur, next.p) / d, cos_next = vertex_cosine(next, cur.p) / d;
  if (!(cos_cur > kGrazingCosine)) return 0.0;
  return cos_cur / std::numbers::pi * cos_next / d2;
}

class EllipsoidalPaths final : public LongerPaths {
 public:
  EllipsoidalPaths(const EstimatorInputs& in, const ConnectionMesh& mesh)
      : m_scene(in.scene),
        m_rays(in.rays),
        m_geometry(in.geometry),
        m_mesh(mesh),
        m_walker(in.scene, in.rays, in.config.wall),
        m_min_order(in.config.render.min_order),
        m_max_order(in.config.render.max_order),
        m_tolerance(kPlaneTolerance * in.scene.scale()),
        m_scratch([this] { return Scratch(m_mesh); }) {
    m_normal.reserve(in.scene.triangle_count());
    m_centroid.reserve(in.scene.triangle_count());
    for (std::size_t f = 0; f < in.scene.triangle_count(); ++f) {
      m_normal.push_back(in.scene.triangle(f).normal());
      m_centroid.push_back(in.scene.triangle(f).centroid());
    }
  }

  void render_pair(std::size_t pair, long long samples, const RandomStreams& streams,
                   double* row) const override {
    Scratch& sc = m_scratch.local();
    const WallSpot& l = m_geometry.laser(pair);
    const WallSpot& s = m_geometry.sensor(pair);
    build_table(l, &sc.laser_table);
    if (s.p == l.p)
      sc.sensor_table = sc.laser_table;
    else
      build_table(s, &sc.sensor_table);
    sc.path.laser_table = &sc.laser_table;
    sc.path.sensor_table = &sc.sensor_table;
    const int first = std::max(4, m_min_order);
    const int walk_vertices = m_max_order - 2;  // the end splits of the highest order
    for (long long i = 0; i < samples; ++i) {
      const std::uint64_t base = std::uint64_t(i) * kStreamsPerSample;
      Pcg32 rl = streams.for_path_extension(pair, base);
      Pcg32 rs = streams.for_path_extension(pair, base + 1);
      trace(l, sc.laser_table, walk_vertices, rl, &sc.from_laser);
      trace(s, sc.sensor_table, walk_vertices, rs, &sc.from_sensor);
      for (int n = first; n <= m_max_order; ++n) {
        Pcg32 rc = streams.for_path_extension(pair, base + 2 + std::uint64_t(n));
        double* out = row + std::size_t(n - m_min_order) * std::size_t(m_geometry.bins);
        end_splits(sc, pair, n, out);
        for (int c = 1; c <= n - 2; ++c) connect(sc, pair, n, c, rc, out);
      }
    }
  }

 private:
  void build_table(const WallSpot& spot, SpotTable* t) const {
    const std::size_t nt = m_normal.size();
    t->cdf.resize(nt);
    t->density.resize(nt);
    double total = 0.0;
    for (std::size_t f = 0; f < nt; ++f) {
      const Vec3 d = m_centroid[f] - spot.p;
      const double d2 = d.squaredNorm(), id = 1.0 / std::sqrt(d2);
      const Vec3& p0 = m_mesh.bvh.triangle(std::uint32_t(f)).p0;
      double w = 0.0;
      if (std::abs(m_normal[f].dot(spot.p - p0)) > m_tolerance && d2 > 0.0)
        w = m_mesh.area[f] * m_scene.albedo[f] * std::max(spot.n.dot(d) * id, kCosineFloor) *
            std::max(std::abs(m_normal[f].dot(d)) * id, kCosineFloor) / d2;
      total += w;
      t->cdf[f] = total;
      t->density[f] = w;
    }
    for (std::size_t f = 0; f < nt; ++f) {
      t->cdf[f] = total > 0.0 ? t->cdf[f] / total : 0.0;
      t->density[f] = total > 0.0 && m_mesh.area[f] > 0.0 ? t->density[f] / (total * m_mesh.area[f]) : 0.0;
    }
  }

  // A walk of up to `vertices` vertices beyond the spot: the first by area (SpotTable, three
  // numbers, and a shadow ray), then two numbers per step, drawn until it ends (so a longer walk
  // extends a shorter one number for number).
  void trace(const WallSpot& spot, const SpotTable& table, int vertices, Pcg32& rng,
             Walk* w) const {
    w->v[0] = wall_vertex(spot, m_geometry.wall_albedo);
    w->count = 1;
    if (vertices < 1 || table.cdf.empty() || !(table.cdf.back() > 0.0)) return;
    const double u0 = rng.next_double(), u1 = rng.next_double(), u2 = rng.next_double();
    const std::size_t f = std::size_t(
        std::upper_bound(table.cdf.begin(), table.cdf.end() - 1, u0) - table.cdf.begin());
    if (!(table.density[f] > 0.0)) return;
    const Triangle& t = m_mesh.bvh.triangle(std::uint32_t(f));
    const double r = std::sqrt(u1);
    const Vec3 x = (1.0 - r) * t.p0 + (r * (1.0 - u2)) * t.p1 + (r * u2) * t.p2;
    if (!(spot.n.dot(x - spot.p) > 0.0) || !m_rays.visible(spot.p, x)) return;
    w->v[1] = {x, m_normal[f], m_scene.albedo[f], false};
    w->face[1] = std::uint32_t(f);
    w->count = 2;
    WalkStep st;
    while (w->count <= vertices) {
      const int k = w->count;
      const double a = rng.next_double(), b = rng.next_double();
      if (!m_walker.step(w->v[k - 2], w->v[k - 1], w->face[k - 1], a, b, &st)) return;
      w->v[k] = st.next;
      w->face[k] = st.face;
      ++w->count;
    }
  }

  // The end splits of order n: the laser walk's first n - 2 vertices joined to s, the sensor
  // walk's joined to l.
  void end_splits(Scratch& sc, std::size_t pair, int n, double* out) const {
    Path& p = sc.path;
    p.n = n;
    if (sc.from_laser.count >= n - 1) {
      for (int i = 0; i < n - 1; ++i) {
        p.v[i] = sc.from_laser.v[i];
        p.face[i] = sc.from_laser.face[i];
      }
      p.v[n - 1] = sc.from_sensor.v[0];
      if (m_rays.visible(p.v[n - 2].p, p.v[n - 1].p)) record(sc, pair, -1, 0.0, out);
    }
    if (sc.from_sensor.count >= n - 1) {
      p.v[0] = sc.from_laser.v[0];
      for (int i = 1; i < n; ++i) {
        p.v[i] = sc.from_sensor.v[n - 1 - i];
        p.face[i] = sc.from_sensor.face[n - 1 - i];
      }
      if (m_rays.visible(p.v[0].p, p.v[1].p)) record(sc, pair, -1, 0.0, out);
    }
  }

  // The connection at c of order n: prefix v1..v_{c-1}, suffix v_{c+1}..v_{n-2}, one sample in
  // every bin the spheroid reaches.
  void connect(Scratch& sc, std::size_t pair, int n, int c, Pcg32& rng, double* out) const {
    const int p_len = c - 1, q_len = n - 2 - c;
    if (sc.from_laser.count <= p_len || sc.from_sensor.count <= q_len) return;
    Path& p = sc.path;
    p.n = n;
    for (int i = 0; i < c; ++i) {
      p.v[i] = sc.from_laser.v[i];
      p.face[i] = sc.from_laser.face[i];
    }
    for (int j = 0; j <= q_len; ++j) {
      p.v[n - 1 - j] = sc.from_sensor.v[j];
      p.face[n - 1 - j] = sc.from_sensor.face[j];
    }
    double t1 = 0.0, t2 = 0.0;
    for (int i = 1; i < c; ++i) t1 += (p.v[i].p - p.v[i - 1].p).norm();
    for (int i = c + 1; i < n - 1; ++i) t2 += (p.v[i + 1].p - p.v[i].p).norm();
    const double t0 = m_geometry.t_start - m_geometry.leg_offset(pair) - t1 - t2;  // tau at bin 0
    EllipsoidalConnection& conn = sc.sample;
    const int k0 = bind(conn, p, c, t0, 0, m_geometry.bins - 1);
    if (k0 < 0) return;
    for (int k = k0; k <= conn.last_bin(); ++k) {
      if (!(conn.bin_weight(k) > 0.0)) continue;
      const double u = rng.next_double(), u_arc = rng.next_double();
      ConnectionSample cs;
      if (!conn.sample(k, u, u_arc, &cs)) continue;
      p.v[c] = {cs.x, m_normal[cs.triangle], m_scene.albedo[cs.triangle], false};
      p.face[c] = cs.triangle;
      if (!(path_throughput(p.v.data(), std::size_t(n)) > 0.0)) continue;
      if (!m_rays.visible(p.v[c - 1].p, cs.x) || !m_rays.visible(cs.x, p.v[c + 1].p)) continue;
      record(sc, pair, c, 1.0 / cs.inv_pdf, out, k);
    }
  }

  // Binds `conn` to the connection at c of path p (foci v_{c-1}, v_{c+1}; tau at bin 0 = t0) for
  // the bins [k_lo, k_hi] the spheroid can reach, with the importances of every candidate.
  // Returns the first bin, or -1 when nothing can be reached.
  int bind(EllipsoidalConnection& conn, const Path& p, int c, double t0, int k_lo, int k_hi) const {
    const PathVertex &a = p.v[c - 1], &b = p.v[c + 1];
    Vec3 ma, mb;
    if (!reflecting_side(a, c >= 2 ? &p.v[c - 2] : nullptr, &ma) ||
        !reflecting_side(b, c + 2 < p.n ? &p.v[c + 2] : nullptr, &mb))
      return -1;
    const double dt = m_geometry.delta_t;
    const PathLengthRange reach = path_length_bounds_fast(a.p, b.p, m_mesh.bvh.bounds());
    const int k0 = std::max(k_lo, int(std::floor((reach.min - t0) / dt)));
    const int k1 = std::min(k_hi, int(std::floor((reach.max - t0) / dt)));
    if (k0 > k1) return -1;
    const std::size_t nt = conn.query(a.p, b.p, t0, dt, k0, k1);
    if (nt == 0) return -1;
    for (std::size_t i = 0; i < nt; ++i) conn.set_importance(i, importance(conn.triangle(i), a, ma, b, mb));
    conn.build();
    return k0;
  }

  // The normal of the side of focus f that reflects towards the connection vertex: the wall's
  // front; for a hidden focus the side its outer neighbour lies on. False when the outer
  // neighbour lies in f's plane (the path then carries nothing).
  static bool reflecting_side(const PathVertex& f, const PathVertex* outer, Vec3* m) {
    if (f.on_wall || !outer) {
      *m = f.n;
      return true;
    }
    const double side = f.n.dot(outer->p - f.p);
    if (side == 0.0) return false;
    *m = side > 0.0 ? f.n : Vec3(-f.n);
    return true;
  }

  // How much triangle id matters for the connection between foci a and b (ma, mb: their
  // reflecting sides). 0 only where every point of it contributes 0: the foci on opposite sides
  // of its plane or in it (the opaque rule at the connection vertex), or the triangle wholly
  // behind a focus' reflecting side. Otherwise area x the integrand at the centroid with floors
  // (deterministic in the foci: the density of another strategy is evaluated with it again).
  double importance(std::uint32_t id, const PathVertex& a, const Vec3& ma, const PathVertex& b,
                    const Vec3& mb) const {
    const Triangle& t = m_mesh.bvh.triangle(id);
    const Vec3& n = m_normal[id];
    const double sa = n.dot(a.p - t.p0), sb = n.dot(b.p - t.p0);
    if (std::abs(sa) <= m_tolerance || std::abs(sb) <= m_tolerance || !(sa * sb > 0.0)) return 0.0;
    auto in_front = [&](const PathVertex& f, const Vec3& m) {
      return std::max({m.dot(t.p0 - f.p), m.dot(t.p1 - f.p), m.dot(t.p2 - f.p)}) > m_tolerance;
    };
    if (!in_front(a, ma) || !in_front(b, mb)) return 0.0;
    const Vec3 da = m_centroid[id] - a.p, db = m_centroid[id] - b.p;
    const double da2 = da.squaredNorm(), db2 = db.squaredNorm();
    if (!(da2 > 0.0) || !(db2 > 0.0)) return 0.0;
    const double ia = 1.0 / std::sqrt(da2), ib = 1.0 / std::sqrt(db2);
    const double ca = std::max(ma.dot(da) * ia, kCosineFloor);
    const double cb = std::max(mb.dot(db) * ib, kCosineFloor);
    const double cxa = std::abs(n.dot(da)) * ia, cxb = std::abs(n.dot(db)) * ib;
    return m_mesh.area[id] * m_scene.albedo[id] * ca * cb * (cxa * cxb + kProductFloor) /
           (da2 * db2);
  }

  // Adds f(path) / sum_s p_s(path) to the path's bin (bin: known for a connection sample, -1 to
  // take it from the length). own: the strategy that drew it (c, with density own_pdf of its
  // connection vertex), or -1 for an end split.
  void record(Scratch& sc, std::size_t pair, int own, double own_pdf, double* out,
              int bin = -1) const {
    Path& p = sc.path;
    const int n = p.n;
    const double f = path_throughput(p.v.data(), std::size_t(n));
    if (!(f > 0.0)) return;
    p.along[0] = 0.0;
    for (int i = 1; i < n; ++i) p.along[i] = p.along[i - 1] + (p.v[i].p - p.v[i - 1].p).norm();
    const double leg = m_geometry.leg_offset(pair);
    if (bin < 0) bin = m_geometry.bin_of(p.along[n - 1] + leg);
    if (bin < 0) return;
    // The first vertex from each spot by its table, the others by the walk's steps.
    auto first = [&](const SpotTable* t, int i) {
      return p.v[i].on_wall ? 0.0 : t->density[p.face[i]];
    };
    for (int i = 1; i <= n - 2; ++i) {
      p.fwd[i] = i == 1 ? first(p.laser_table, 1) : step_pdf(&p.v[i - 2], p.v[i - 1], p.v[i]);
      p.bwd[i] = i == n - 2 ? first(p.sensor_table, n - 2)
                            : step_pdf(&p.v[i + 2], p.v[i + 1], p.v[i]);
    }
    p.prefix[0] = 1.0;
    for (int i = 1; i <= n - 2; ++i) p.prefix[i] = p.prefix[i - 1] * p.fwd[i];
    p.suffix[n - 1] = 1.0;
    for (int i = n - 2; i >= 1; --i) p.suffix[i] = p.suffix[i + 1] * p.bwd[i];
    // The end splits, then every connection that can draw v_c (a hidden vertex).
    double sum = p.prefix[n - 2] + p.suffix[1];
    for (int c = 1; c <= n - 2; ++c) {
      const double walks = p.prefix[c - 1] * p.suffix[c + 1];
      if (!(walks > 0.0) || p.v[c].on_wall) continue;
      sum += walks * (c == own ? own_pdf : connection_pdf(sc.eval, p, c, bin, leg));
    }
    if (sum > 0.0) out[bin] += f / sum;
  }

  // The density with which the connection at c draws v_c in bin k (the same binding as when it
  // samples; the pick weights of a bin do not depend on the other bins of the window).
  double connection_pdf(EllipsoidalConnection& conn, const Path& p, int c, int k,
                        double leg) const {
    const double t1 = p.along[c - 1], t2 = p.along[p.n - 1] - p.along[c + 1];
    const double t0 = m_geometry.t_start - leg - t1 - t2;
    if (bind(conn, p, c, t0, k, k) < 0) return 0.0;
    return conn.pdf(k, p.face[c], p.v[c].p);
  }

  const Scene& m_scene;
  const EmbreeScene& m_rays;
  const CaptureGeometry& m_geometry;
  const ConnectionMesh& m_mesh;
  PathWalker m_walker;
  int m_min_order, m_max_order;
  double m_tolerance;
  std::vector<Vec3> m_normal, m_centroid;
  mutable tbb::enumerable_thread_specific<Scratch> m_scratch;
};

}  // namespace

std::unique_ptr<LongerPaths> make_ellipsoidal_paths(const EstimatorInputs& in,
                                                    const ConnectionMesh& mesh) {
  if (in.config.render.max_order <= 3 || !no_interreflection_reason(in.scene, in.config).empty())
    return nullptr;
  return std::make_unique<EllipsoidalPaths>(in, mesh);
}

}  // namespace ellipsis
