// The strip sampler (ellipsoidal_connection.h; docs/rendering.md, "Strips"): a point uniform by
// area on a triangle's part in a bin, for the triangles whose path length rises along every
// line of the strip parametrization. Levels t are those of the linear interpolant of path
// length over the triangle (its vertex values g0 <= g1 <= g2 at q0, q1, q2); level t's segment
// runs from the edge q0 q2 to the edge q0 q1 below g1 and to q1 q2 above it, and (t, s) is the
// point at fraction s along it. The segments are as long as the tent's density at t says, so
// the area element is area x tent(t) dt ds. With s uniform and t from the tent between the
// levels where line s reaches the bin's ends, the density by area is 1 / (area x the tent's mass
// between them): nearly the same on every line, so a triangle's samples in a bin differ only by
// the integrand (with the tent's tau and the section's arcs, each sample carried the ratio of
// the true area density in tau to the tent's). Every sample still lies exactly in its bin.
#include <algorithm>
#include <cmath>

#include "ellipsis/render/ellipsoidal_connection.h"

namespace ellipsis {

namespace {

// How far path length's gradient may turn a line of the parametrization from the
// interpolant's, as a share of the interpolant's rise along it (strip_fits): below 1 path
// length rises along every line; 0.9 leaves a margin for rounding. On the bunny (a 2 x 2 scan of
// the 32 x 32 bench's extent) the triangles that span several bins pass with 79 % at 0.5, 89 %
// at 1 (the bound is loose: it takes the gradient's turn over the whole diameter).
constexpr double kStripMaxTurn = 0.9;

}  // namespace

// Each vertex's rank is the number of vertices before it in a stable sort (smaller, or equal
// with a lower index), and vertex v goes to bits 2 x rank: comparisons without branches (the
// swaps of a sorting network branched on the data and mispredicted). The same order as the
// stable sort, ties included (tested against it).
std::uint8_t EllipsoidalConnection::vertex_order(const std::array<double, 3>& d) {
  // Vertex 0 adds zero bits wherever it ranks.
  const int r1 = int(d[0] <= d[1]) + int(d[2] < d[1]);
  const int r2 = int(d[0] <= d[2]) + int(d[1] <= d[2]);
  return std::uint8_t((1 << (2 * r1)) | (2 << (2 * r2)));
}

// Whether triangle i is sampled in strips, and if so its vertex order and the interpolant's
// middle value. Along a line s = const, d tau / dt = grad(tau) . dx/dt, and grad(lin) . dx/dt = 1.
// Over the triangle the gradient moves by at most lambda x diameter, lambda = 1 / d1 + 1 / d2 the
// bound on the Hessian of |x - f1| + |x - f2| (d the foci's distances to the triangle, at least
// the nearest vertex's less the diameter), and along every edge it equals the interpolant's
// somewhere (the mean value theorem), while dx/dt is a convex combination of edges over their
// rises. So d tau / dt >= 1 - lambda x diameter x max |edge| / rise. A triangle inside one bin
// needs no level found: every point of it is in the bin.
bool EllipsoidalConnection::strip_fits(std::size_t i, const std::array<double, 3>& r1,
                                       const std::array<double, 3>& r2,
                                       const std::array<double, 3>& d) {
  TriangleState& ts = m_tri[i];
  const std::uint8_t order = vertex_order(d);
  ts.strip_order = order;
  ts.strip_g1 = d[(order >> 2) & 3];
  const PathLengthRange& range = m_ranges[i];
  const double tau0 = std::max(0.0, m_t0 + ts.k_first * m_dt),
               tau1 = m_t0 + (ts.k_first + 1) * m_dt;
  if (range.min >= tau0 && range.max < tau1) return true;  // its whole range in one bin
  const std::uint32_t slot = m_slots[i];
  const double diam = m_mesh.slot_diameter[slot];
  const double d1 = std::min({r1[0], r1[1], r1[2]}) - diam;
  const double d2 = std::min({r2[0], r2[1], r2[2]}) - diam;
  if (!(d1 > 0.0 && d2 > 0.0)) return false;
  // Squared, without a square root or a division per edge: |edge|^2 <= (bound x rise)^2.
  const auto& l2 = m_mesh.slot_edge_length2[slot];
  const double bound = kStripMaxTurn * d1 * d2 / ((d1 + d2) * diam);
  const double b2 = bound * bound;
  const double r01 = d[1] - d[0], r12 = d[2] - d[1], r20 = d[0] - d[2];
  return l2[0] < b2 * r01 * r01 && l2[1] < b2 * r12 * r12 && l2[2] < b2 * r20 * r20;
}

// Whether triangle i takes the strip sampler, decided at its first pick (model_tau leaves -1
// where the strips may fit), from the same vertex distances as the tau model's.
bool EllipsoidalConnection::is_strip(std::size_t i) {
  TriangleState& ts = m_tri[i];
  if (ts.strip < 0) {
    const VertexDistances vd = vertex_distances(i);
    ts.strip = strip_fits(i, vd.r1, vd.r2, vd.d) ? 1 : 0;
  }
  return ts.strip > 0;
}

// Triangle i's vertices in increasing path length and the bin's ends.
void EllipsoidalConnection::strip_of(std::size_t i, int k, Strip* st) const {
  const TriangleState& ts = m_tri[i];
  const Triangle& tri = m_mesh.bvh.slot_triangle(m_slots[i]);
  const Vec3* p[3] = {&tri.p0, &tri.p1, &tri.p2};
  st->q0 = *p[ts.strip_order & 3];
  st->q1 = *p[(ts.strip_order >> 2) & 3];
  st->q2 = *p[(ts.strip_order >> 4) & 3];
  st->linear = Tent(ts.tent.g0, ts.strip_g1, ts.tent.g2);
  st->tau0 = std::max(0.0, m_t0 + k * m_dt);
  st->tau1 = m_t0 + (k + 1) * m_dt;
}

// Line s: straight from q0 to its point at the middle level, and from there to q2.
EllipsoidalConnection::StripLine EllipsoidalConnection::strip_line(const Strip& st, double s) {
  const Tent& g = st.linear;
  const Vec3 long_edge = (st.q2 - st.q0) / (g.g2 - g.g0);
  StripLine line;
  const Vec3 a = st.q0 + (g.g1 - g.g0) * long_edge;  // the long edge at the middle level
  line.kink = a + s * (st.q1 - a);
  line.lower =
      g.g1 > g.g0 ? Vec3((1.0 - s) * long_edge + (s / (g.g1 - g.g0)) * (st.q1 - st.q0)) : long_edge;
  // A level top edge (g1 = g2) is the last segment itself: nothing above the kink.
  line.upper = g.g2 > g.g1 ? Vec3((1.0 - s) * long_edge + (s / (g.g2 - g.g1)) * (st.q2 - st.q1))
                           : Vec3::Zero();
  return line;
}

Vec3 EllipsoidalConnection::line_point(const Strip& st, const StripLine& line, double t) {
  const Tent& g = st.linear;
  return t < g.g1 ? Vec3(st.q0 + (t - g.g0) * line.lower)
                  : Vec3(line.kink + (t - g.g1) * line.upper);
}

// Where the ray x = p + r dir (r >= 0) leaves the spheroid of path length `target`, the quadric
// ((x - c).u)^2 / a^2 + |(x - c) - ((x - c).u) u|^2 / b^2 = 1 (a = target / 2, b^2 = a^2 - h^2;
// the sphere of radius a where the foci coincide): the larger root of a quadratic in r, in the
// form without cancellation. -1 where the ray does not meet it.
double EllipsoidalConnection::leave_spheroid(const Vec3& p, const Vec3& dir, double target) const {
  const Vec3 q = p - m_foci.centre;
  const double a2 = 0.25 * target * target;
  double qa, qb, qc;
  if (m_same_foci) {
    qa = dir.squaredNorm();
    qb = 2.0 * dir.dot(q);
    qc = q.squaredNorm() - a2;
  } else {
    const double b2 = a2 - m_foci.h * m_foci.h;
    if (!(b2 > 0.0)) return -1.0;
    const Vec3& u = m_foci.axis;
    const double qu = q.dot(u), du = dir.dot(u);
    qa = du * du / a2 + (dir.squaredNorm() - du * du) / b2;
    qb = 2.0 * (qu * du / a2 + (q.dot(dir) - qu * du) / b2);
    qc = qu * qu / a2 + (q.squaredNorm() - qu * qu) / b2 - 1.0;
  }
  const double disc = qb * qb - 4.0 * qa * qc;
  if (!(qa > 0.0) || !(disc >= 0.0)) return -1.0;
  const double root = std::sqrt(disc);
  return qb > 0.0 ? (2.0 * qc) / (-qb - root) : (-qb + root) / (2.0 * qa);
}

// The level at which line s reaches path length `target`: path length rises along the line
// (strip_fits), so it is where the piece that holds `target` leaves that spheroid.
double EllipsoidalConnection::strip_level(const Strip& st, const StripLine& line, double kink_tau,
                                          double target) const {
  const Tent& g = st.linear;
  if (g.g1 > g.g0 && target <= kink_tau) {
    const double r = leave_spheroid(st.q0, line.lower, target);
    return std::clamp(r >= 0.0 ? g.g0 + r : g.g0, g.g0, g.g1);
  }
  if (!(g.g2 > g.g1)) return g.g2;
  const double r = leave_spheroid(line.kink, line.upper, target);
  return std::clamp(r >= 0.0 ? g.g1 + r : g.g1, g.g1, g.g2);
}

// Line s's levels in the bin, [t_lo, t_hi): from where its path length reaches tau0 to where it
// reaches tau1 (the line starts at q0, path length g0, and ends at q2, g2).
bool EllipsoidalConnection::strip_span(const Strip& st, const StripLine& line, double* t_lo,
                                       double* t_hi) const {
  const Tent& g = st.linear;
  const bool lo_inside = st.tau0 > g.g0, hi_inside = st.tau1 < g.g2;
  const double kink_tau = lo_inside || hi_inside ? m_foci.path_length(line.kink) : 0.0;
  *t_lo = lo_inside ? strip_level(st, line, kink_tau, st.tau0) : g.g0;
  *t_hi = hi_inside ? strip_level(st, line, kink_tau, st.tau1) : g.g2;
  return *t_hi > *t_lo;
}

bool EllipsoidalConnection::sample_strip(std::size_t i, int k, double v, double u_arc,
                                         double weight, ConnectionSample* out) const {
  Strip st;
  strip_of(i, k, &st);
  const StripLine line = strip_line(st, u_arc);
  double t_lo, t_hi;
  if (!strip_span(st, line, &t_lo, &t_hi)) return false;
  const Tent& g = st.linear;
  const double c_lo = g.cdf(t_lo), mass = g.cdf(t_hi) - c_lo;
  if (!(mass > 0.0)) return false;
  const double t = std::clamp(g.inverse(c_lo + v * mass), t_lo, t_hi);
  const Vec3 x = line_point(st, line, t);
  const double tau = m_foci.path_length(x);
  if (!(tau >= st.tau0 && tau < st.tau1)) return false;  // only by rounding at the bin's ends
  out->x = x;
  out->triangle = triangle(i);
  out->tau = tau;
  out->inv_pdf = m_mesh.slot_area[m_slots[i]] * mass * weight;
  return true;
}

// sample_strip's density by area at a point x of triangle i, in bin k, given the triangle: x's
// level from its barycentric coordinates, its line from its place along the level's segment.
double EllipsoidalConnection::strip_pdf(std::size_t i, int k, const Vec3& x) const {
  Strip st;
  strip_of(i, k, &st);
  const double tau = m_foci.path_length(x);
  if (!(tau >= st.tau0 && tau < st.tau1)) return 0.0;
  const Tent& g = st.linear;
  const Vec3 e1 = st.q1 - st.q0, e2 = st.q2 - st.q0, r = x - st.q0;
  const double d00 = e1.dot(e1), d01 = e1.dot(e2), d11 = e2.dot(e2);
  const double d20 = r.dot(e1), d21 = r.dot(e2), det = d00 * d11 - d01 * d01;
  if (!(det > 0.0)) return 0.0;
  const double b1 = (d11 * d20 - d01 * d21) / det, b2 = (d00 * d21 - d01 * d20) / det;
  const double t = std::clamp(g.g0 + b1 * (g.g1 - g.g0) + b2 * (g.g2 - g.g0), g.g0, g.g2);
  // Level t's segment, from the long edge to the other two.
  const Vec3 a = strip_line(st, 0.0).lower * (t - g.g0) + st.q0;
  const Vec3 b = line_point(st, strip_line(st, 1.0), t);
  const double len2 = (b - a).squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((x - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
  const StripLine line = strip_line(st, s);
  double t_lo, t_hi;
  if (!strip_span(st, line, &t_lo, &t_hi)) return 0.0;
  const double mass = g.cdf(t_hi) - g.cdf(t_lo);
  if (!(mass > 0.0)) return 0.0;
  return 1.0 / (m_mesh.slot_area[m_slots[i]] * mass * m_tri[i].inv_keep);
}

}  // namespace ellipsis
