// The measured-rate model of a triangle's area over tau (ellipsoidal_connection.h;
// docs/rendering.md, "How an ellipsoidal sample is drawn"), for the triangles the tent fits
// badly: those whose minimum lies well inside them or on an edge, and those whose tent has a
// large measured error (the triangles facing the foci, over which the path length is far from
// linear). The first time a sample picks such a (triangle, bin) candidate, dA/dtau
// (EllipseSection::area_rate) times the integrand's fall with tau (falloff) is measured at
// kRateNodes taus of the bin's overlap with the triangle's range, and tau's density is piecewise
// linear between them plus a uniform share. Where the overlap starts at a minimum on an edge or
// inside the triangle, the section is born there as a short chord (or a whole small ellipse), so
// the rate rises as the square root of tau - min (or jumps): the first piece rises as sqrt(x)
// instead of x. Without that the first piece underestimated the rate near the start by up to 6x,
// the samples there carrying 2-5x their bin's value. A minimum on an edge close to a vertex ends
// its rise at that vertex, the lowest (the chord then reaches the vertex and the section turns
// into the wedge of its two edges): the first piece ends there when that is before the piece's
// even end, and the other pieces split the rest evenly but for the rate's kinks (rate_nodes). (A
// bunny triangle 2 cm across, facing its spot, its minimum 4 um of path length below that vertex in
// a range of 680 um: its rate reached its plateau within 10 um, and the square root over an even
// eighth of the range made the density a sixth of the true one there; one such sample was the worst
// bin of a 1-sample render, 6.3x its value and 4.2 % of the render's squared error.) The model only
// shapes probabilities: the estimate divides by the density it sampled from, so it stays unbiased.
#include <algorithm>
#include <array>
#include <cmath>

#include "ellipsis/geometry/path_length.h"
#include "ellipsis/render/ellipsoidal_connection.h"

namespace ellipsis {

namespace {

// The nodes at the range's ends are moved this share of the overlap inside it: at the exact
// minimum or maximum the section has no measure (compute_section reports none at a tangency),
// while just inside, a minimum on an edge or inside the triangle already has its rate.
constexpr double kEndInset = 1e-6;
// Bisection steps for the square-root piece's inverse (2^-40 of the piece: below rounding).
constexpr int kInverseSteps = 40;
// The uniform share of the tau density under the model: it keeps the density positive where a
// node measured no section (a tangency) and bounds a sample's weight where the interpolation
// falls below the true rate.
constexpr double kRateUniform = 0.05;
// Relative difference of the exact minimum and the lowest vertex value below which the minimum
// is that vertex (the two are computed differently: rounding).
constexpr double kVertexTolerance = 1e-12;

// Integral over [0, y^2 h] of r0 + (r1 - r0) sqrt(x / h): h (r0 y^2 + 2/3 (r1 - r0) y^3).
double sqrt_piece_mass(double r0, double r1, double h, double y) {
  return h * y * y * (r0 + (2.0 / 3.0) * (r1 - r0) * y);
}

}  // namespace

// The node taus of candidate triangle i's rate model over [lo, hi] whose first piece is `first`
// wide: the other pieces split the rest evenly, and the taus where the rate kinks take the even
// nodes nearest to them. A flat triangle's section rate is smooth except where the section
// passes a vertex (its arcs change edges) and where it leaves an edge whose path length has its
// minimum inside it (the arc on that side shrinks to a point): there it drops. Where such a
// tau fell inside a piece the linear interpolation cut the corner: on the bunny, a triangle
// whose top edge rises 0.03 mm of path length against 7 mm for the other two had a rate 1.2 mm
// below its middle vertex 17x the rate at it, rising up to that edge's minimum, and with the even
// nodes 0.6 mm apart (falling there) its samples near the top carried up to 2.3x its others (the
// 32x32 bench scene's worst bin at 4 samples; the same in each of the next four). The edges'
// minima come first (the drops), then the vertex values (the kinks).
void EllipsoidalConnection::rate_nodes(std::size_t i, double lo, double hi, double first,
                                       double* taus) const {
  const double rest = (hi - lo - first) / (kRatePieces - 1);
  taus[0] = lo;
  for (int n = 1; n < kRatePieces; ++n) taus[n] = lo + first + rest * double(n - 1);
  taus[kRatePieces] = hi;
  // A kink this share of a piece from a node already there moves none: the node is as good.
  constexpr double kKinkMargin = 1e-3;
  const Triangle& tri = m_mesh.bvh.slot_triangle(m_slots[i]);
  const Vec3* p[3] = {&tri.p0, &tri.p1, &tri.p2};
  std::array<double, 6> kinks;
  for (int e = 0; e < 3; ++e)
    kinks[std::size_t(e)] = segment_path_length_min(m_foci.f1, m_foci.f2, *p[e], *p[(e + 1) % 3]);
  for (int v = 0; v < 3; ++v) kinks[std::size_t(3 + v)] = m_foci.path_length(*p[v]);
  // Nearness is by value, so the nodes are sorted once, after every kink has taken its node.
  bool moved[kRateNodes] = {};
  for (const double v : kinks) {
    if (!(v > taus[1] + kKinkMargin * rest && v < hi - kKinkMargin * rest)) continue;
    const auto near = [&](int n) { return std::abs(taus[n] - v) <= kKinkMargin * rest; };
    bool there = false;  // a node is there already
    for (int n = 1; n <= kRatePieces; ++n) there |= near(n);
    if (there) continue;
    int best = -1;
    for (int n = 2; n < kRatePieces; ++n)
      if (!moved[n] && (best < 0 || std::abs(taus[n] - v) < std::abs(taus[best] - v))) best = n;
    if (best < 0) continue;
    taus[best] = v;
    moved[best] = true;
  }
  std::sort(taus + 2, taus + kRatePieces);
}

// Candidate j's nodes (triangle i = its index, bin k): measured the first time it is picked, so
// the cost grows with the samples, not with the candidates. The pick weights stay the tent's or the
// exact areas (build_bins): the model shapes only the tau density inside the overlap.
void EllipsoidalConnection::apply_rate_model(std::uint32_t j, Overlap* o) {
  Candidate& c = m_cands[j];
  const TriangleState& ts = m_tri[c.index];
  if (!(o->len > 0.0)) return;
  const PathLengthRange& r = m_ranges[c.index];
  const double lo = o->lo, len = o->len, hi = lo + len;
  // The section is born inside the bin (the minimum on an edge or inside the triangle, below
  // its lowest vertex value) rather than at a vertex, where it grows linearly.
  const bool born_inside = lo <= r.min && r.min < ts.tent.g0 - kVertexTolerance * ts.tent.g2;
  // A tent triangle's first bin when its section is born below the tent's lowest vertex value:
  // the tent has nothing there and the area rises as a square root (one such sample of a
  // bunny triangle carried 44x its bin's value: the worst bin of a 64-sample render, 2.5x).
  // And its bins over a nearly level piece (kNearLevelDeficit), where the tent's density is off
  // by the dip of the piece's edge (a bunny triangle's first bin: relative spread of its
  // samples' weights 0.097 on the tent, 0.018 on the rates; ConnectionRates tests).
  const bool near_level =
      (ts.near_level_low && lo < ts.strip_g1) || (ts.near_level_high && hi > ts.strip_g1);
  if (!ts.rate_model && !(ts.use_tent && (born_inside || near_level))) return;
  if (c.rates < 0) {
    // The first piece's width: an even share of the overlap, or up to the lowest vertex's tau.
    const double even = len / kRatePieces;
    const double first =
        born_inside && ts.tent.g0 > lo && ts.tent.g0 < lo + even ? ts.tent.g0 - lo : even;
    c.rates = std::int32_t(m_rates.size());
    m_rate_taus.resize(m_rate_taus.size() + kRateNodes);
    double* taus = &m_rate_taus[std::size_t(c.rates)];
    rate_nodes(c.index, lo, hi, first, taus);
    const SectionSetup& st = setup_of(c.index);
    for (int n = 0; n < kRateNodes; ++n) {
      double t = taus[n];
      if (n == 0 && lo <= r.min) t = lo + std::min(kEndInset * len, 0.5 * first);
      if (n == kRatePieces && hi >= r.max) t = hi - kEndInset * len;
      EllipseSection sec;
      const double rate = compute_section(st, t, &sec) ? sec.area_rate() : 0.0;
      // Times the integrand's fall: by the area alone the far end of a bin would be sampled as
      // often as its area says, though it carries less (on a plane facing a confocal spot
      // across 10 cm bins, area rate ~ tau and integrand ~ tau^-8, that doubled the error of
      // the uniform density).
      m_rates.push_back(rate * falloff(hi, t));
    }
  }
  o->rate = c.rates;
  o->sqrt_start = born_inside;
  const double* q = &m_rates[std::size_t(c.rates)];
  const double* taus = &m_rate_taus[std::size_t(c.rates)];
  const double first = taus[1] - taus[0];
  double mass =
      o->sqrt_start ? sqrt_piece_mass(q[0], q[1], first, 1.0) : 0.5 * first * (q[0] + q[1]);
  for (int n = 1; n < kRatePieces; ++n) mass += 0.5 * (taus[n + 1] - taus[n]) * (q[n] + q[n + 1]);
  // The uniform share as a constant added to every node: the density stays one piecewise
  // function, so one number maps to tau monotonically and the stratification of the bin's
  // samples carries over to tau (a separate uniform branch, as the tent has, split the
  // stratified numbers in two streams over the whole overlap: 10x the error of the uniform
  // density alone on a plane facing the spot).
  o->rate_floor = mass > 0.0 ? kRateUniform / (1.0 - kRateUniform) * mass / len : 0.0;
  o->rate_mass = mass + o->rate_floor * len;
  o->beta = 0.0;
  o->gamma = 0.0;       // the rates' first piece rises from the range's start: no gap branch
  if (!(mass > 0.0)) {  // the nodes measured nothing (tangencies): the uniform density
    o->rate = -1;
    o->beta = 1.0;
  }
}

// The piece of the model holding tau (0 .. kRatePieces - 1), and tau's share f of it.
int EllipsoidalConnection::rate_piece(const Overlap& o, double tau, double* f) const {
  const double* taus = &m_rate_taus[std::size_t(o.rate)];
  const double x = std::clamp(tau, taus[0], taus[kRatePieces]);
  int j = 0;
  while (j + 1 < kRatePieces && x >= taus[j + 1]) ++j;
  const double h = taus[j + 1] - taus[j];
  *f = h > 0.0 ? std::min(1.0, (x - taus[j]) / h) : 0.0;
  return j;
}

double EllipsoidalConnection::rate_density(const Overlap& o, double tau) const {
  const double* q = &m_rates[std::size_t(o.rate)];
  double f;
  const int j = rate_piece(o, tau, &f);
  const double shape = j == 0 && o.sqrt_start ? std::sqrt(f) : f;
  return std::max(0.0, q[j] + (q[j + 1] - q[j]) * shape) + o.rate_floor;
}

// The tau of the model's CDF at w in [0, 1].
double EllipsoidalConnection::sample_rate_model(const Overlap& o, double w) const {
  const double* q = &m_rates[std::size_t(o.rate)];
  const double* taus = &m_rate_taus[std::size_t(o.rate)];
  double t = w * o.rate_mass;
  for (int j = 0; j < kRatePieces; ++j) {
    const double h = taus[j + 1] - taus[j];
    const double r0 = q[j] + o.rate_floor, r1 = q[j + 1] + o.rate_floor;
    const bool sqrt_piece = j == 0 && o.sqrt_start;
    const double mass = sqrt_piece ? sqrt_piece_mass(r0, r1, h, 1.0) : 0.5 * h * (r0 + r1);
    if (t >= mass && j + 1 < kRatePieces) {
      t -= mass;
      continue;
    }
    const double base = taus[j];
    if (!(h > 0.0)) return base;
    if (sqrt_piece) {
      // Bisection on y = sqrt(x / h): the piece's mass is monotone in y (its density >= 0).
      double ylo = 0.0, yhi = 1.0;
      for (int it = 0; it < kInverseSteps; ++it) {
        const double y = 0.5 * (ylo + yhi);
        (sqrt_piece_mass(r0, r1, h, y) < t ? ylo : yhi) = y;
      }
      const double y = 0.5 * (ylo + yhi);
      return base + y * y * h;
    }
    // r0 x + (r1 - r0) x^2 / (2 h) = t, in the cancellation-free form of the root.
    const double a = 0.5 * (r1 - r0) / h;
    const double root = std::sqrt(std::max(0.0, r0 * r0 + 4.0 * a * t));
    const double den = r0 + root;
    return base + (den > 0.0 ? std::min(2.0 * t / den, h) : 0.0);
  }
  return o.lo + o.len;
}

}  // namespace ellipsis
