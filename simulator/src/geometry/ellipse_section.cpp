#include "ellipsis/geometry/ellipse_section.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ellipsis/geometry/arc_cosine.h"
#include "ellipsis/geometry/closest_point.h"
#include "ellipsis/geometry/disc_area.h"

namespace ellipsis {

namespace {

// The excess window of a setup (SectionSetup::excess_min, excess_max) from its excess range.
void set_excess_window(const Foci& foci, double emin, double emax, SectionSetup* s) {
  // The excess window is widened by kRangeMargin ulp of the configuration's scale; that is
  // what makes the early rejection in compute_section safe. The section is computed in a
  // frame (plane normal, offsets, edge lines) that is the exact configuration moved by a few
  // ulp of that scale, so the frame's own range can start or end a few ulp outside the exact
  // one, and the measure in between would be lost (up to 1e-3 of the area on needles before
  // this margin). Outside the frame's own range compute_section finds no arcs by itself, so
  // the wider window costs nothing but a few calls.
  const double margin =
      kRangeMargin * std::numeric_limits<double>::epsilon() * (s->range.max + foci.centre.norm());
  s->excess_min = std::max(0.0, emin - margin);
  s->excess_max = emax + margin;
}

// Numerically degenerate: an area below 1e-13 of the squared diameter is below the rounding of
// the edge vectors themselves (its plane is undetermined), so the triangle is a segment.
bool degenerate_cross(double cn, double diam) {
  return !(cn > 1e-13 * diam * diam) || !std::isfinite(cn);
}

// The unit in-plane direction of the triangle's longest edge (normal n): a circle's frame axis,
// well conditioned for any triangle.
Vec3 longest_edge_axis(const Triangle& tri, const Vec3& n) {
  Vec3 e = tri.p1 - tri.p0;
  if ((tri.p2 - tri.p1).squaredNorm() > e.squaredNorm()) e = tri.p2 - tri.p1;
  if ((tri.p0 - tri.p2).squaredNorm() > e.squaredNorm()) e = tri.p0 - tri.p2;
  e -= e.dot(n) * n;
  return e.normalized();
}

}  // namespace

SphereSectionFrame sphere_section_frame(const Triangle& tri) {
  SphereSectionFrame f;
  const Vec3 cr = tri.accurate_cross();
  const double cn = cr.norm();
  f.area = 0.5 * cn;
  if (degenerate_cross(cn, tri.diameter())) return f;
  f.n = cr / cn;
  f.a1 = longest_edge_axis(tri, f.n);
  f.a2 = f.n.cross(f.a1);
  // The edges in the frame (differences of the vertices' coordinates, whatever the origin).
  const Vec3* p[3] = {&tri.p0, &tri.p1, &tri.p2};
  double d[3][2];
  for (int i = 0; i < 3; ++i) {
    const Vec3 v = *p[(i + 1) % 3] - *p[i];
    d[i][0] = v.dot(f.a1);
    d[i][1] = v.dot(f.a2);
  }
  // Counter-clockwise by construction (a1 x a2 = n); recomputed from the projected edges so
  // that rounding on slivers can never flip the half-planes.
  const double orient = d[0][0] * (-d[2][1]) - d[0][1] * (-d[2][0]);
  const double sign = orient < 0.0 ? -1.0 : 1.0;
  for (int i = 0; i < 3; ++i) {
    const double len = std::sqrt(d[i][0] * d[i][0] + d[i][1] * d[i][1]);
    if (len > 0.0) {
      f.en[i][0] = -sign * d[i][1] / len;
      f.en[i][1] = sign * d[i][0] / len;
    }
    f.en_norm[i] = std::sqrt(f.en[i][0] * f.en[i][0] + f.en[i][1] * f.en[i][1]);
    f.alpha[i] = std::atan2(f.en[i][1], f.en[i][0]);
  }
  f.degenerate = false;
  return f;
}

SectionSetup prepare_sphere_section(const Foci& foci, const Triangle& tri,
                                    const SphereSectionFrame& frame, const PathLengthRange& range) {
  SectionSetup s;
  // The confocal sphere's excess is the path length itself.
  s.range = range;
  set_excess_window(foci, range.min, range.max, &s);
  s.area = frame.area;
  if (frame.degenerate) return s;
  s.n = frame.n;
  s.a1 = frame.a1;
  s.a2 = frame.a2;
  s.h = 0.0;
  s.dn = s.n.dot(tri.p0 - foci.centre);
  s.o = foci.centre + s.dn * s.n;
  const Vec3* p[3] = {&tri.p0, &tri.p1, &tri.p2};
  for (int i = 0; i < 3; ++i) {
    const Vec3 r = (*p[i] - foci.centre) - s.dn * s.n;  // relative to the centre: well scaled
    s.y[i][0] = r.dot(s.a1);
    s.y[i][1] = r.dot(s.a2);
    s.en[i][0] = frame.en[i][0];
    s.en[i][1] = frame.en[i][1];
    s.ec[i] = s.en[i][0] * s.y[i][0] + s.en[i][1] * s.y[i][1];
    s.alpha[i] = frame.alpha[i];
    s.en_norm[i] = frame.en_norm[i];
  }
  s.sphere = true;
  s.degenerate = false;
  return s;
}

SectionSetup prepare_section(const Foci& foci, const Triangle& tri) {
  // The sphere's setup makes its own frame and reads no cross product.
  return prepare_section(foci, tri, foci.h == 0.0 ? Vec3(Vec3::Zero()) : tri.accurate_cross());
}

SectionSetup prepare_section(const Foci& foci, const Triangle& tri, const Vec3& cr) {
  if (foci.h == 0.0)
    return prepare_sphere_section(foci, tri, sphere_section_frame(tri),
                                  sphere_path_length_range(foci.f1, tri));
  SectionSetup s;
  // The spheroid (h > 0): the exact range as excess path length from the cancellation-free
  // Foci::excess, at the vertices for the max (L is convex), at the candidate minimisers for the
  // min. (The sphere's closed-form range is the closest point's, and its excess is L itself.)
  Vec3 m[5];
  const int count = path_length_minimisers(foci.f1, foci.f2, tri, cr, m);
  const double emax = std::max({foci.excess(tri.p0), foci.excess(tri.p1), foci.excess(tri.p2)});
  double emin = emax;
  for (int i = 0; i < count; ++i) emin = std::min(emin, foci.excess(m[i]));
  // L = 2h + excess: one rounding, and at least as accurate as summing the two distances.
  s.range.min = 2.0 * foci.h + emin;
  s.range.max = 2.0 * foci.h + emax;
  set_excess_window(foci, emin, emax, &s);
  const double cn = cr.norm();
  s.area = 0.5 * cn;
  if (degenerate_cross(cn, tri.diameter())) return s;
  s.n = cr / cn;
  s.h = foci.h;

  const double un = foci.axis.dot(s.n);
  Vec3 v = foci.axis - un * s.n;
  v -= v.dot(s.n) * s.n;  // second pass: v carries rounding of size eps along n, which
                          // normalisation would amplify by 1 / |v| (nearly normal axes)
  double vn = v.norm();
  // Below 1e-12 the section is a circle to a relative 1e-24 (m1 / m2 = a / S): any in-plane
  // direction is an axis. Above it, the direction error eps / |v| moves points by at most
  // (m1 - m2) eps / |v| <= a |v| eps, i.e. rounding.
  if (!(vn > 1e-12)) vn = 0.0;
  s.a1 = vn > 0.0 ? Vec3(v / vn) : longest_edge_axis(tri, s.n);
  s.a2 = s.n.cross(s.a1);
  s.dn = s.n.dot(tri.p0 - foci.centre);
  s.o = foci.centre + s.dn * s.n;
  const double h2 = foci.h * foci.h;
  s.h2un2 = h2 * un * un;
  s.h2v2 = h2 * vn * vn;
  s.kappa = h2 * s.dn * un * vn;

  const Vec3* p[3] = {&tri.p0, &tri.p1, &tri.p2};
  double(&y)[3][2] = s.y;
  for (int i = 0; i < 3; ++i) {
    // p - o = (p - c) - dn n: relative to the centre, so the frame stays well scaled.
    const Vec3 r = (*p[i] - foci.centre) - s.dn * s.n;
    y[i][0] = r.dot(s.a1);
    y[i][1] = r.dot(s.a2);
  }
  // Orientation in the frame is counter-clockwise by construction (a1 x a2 = n); recompute it
  // from the projected coordinates so that rounding on slivers can never flip the half-planes.
  const double orient =
      (y[1][0] - y[0][0]) * (y[2][1] - y[0][1]) - (y[1][1] - y[0][1]) * (y[2][0] - y[0][0]);
  const double sign = orient < 0.0 ? -1.0 : 1.0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const double dx = y[j][0] - y[i][0], dy = y[j][1] - y[i][1];
    const double len = std::sqrt(dx * dx + dy * dy);
    if (len > 0.0) {
      s.en[i][0] = -sign * dy / len;
      s.en[i][1] = sign * dx / len;
    }
    s.ec[i] = s.en[i][0] * y[i][0] + s.en[i][1] * y[i][1];
  }
  s.degenerate = false;
  return s;
}

namespace {

// Keeps the part of `arcs` on the inner side of an edge: the ellipse point at angle phi is
// inside where rho cos(phi - alpha) <= inside (the edge normal's direction alpha and length rho
// in the ellipse's angle, `inside` the centre's signed distance inside the edge). False when
// nothing is left.
bool cut_edge(double rho, double alpha, double inside, ArcSet* arcs) {
  if (!(rho > 0.0)) return true;
  const double gamma = -inside / rho;
  if (gamma <= -1.0) return true;  // the whole ellipse is on the inner side of this edge
  if (!(gamma < 1.0)) {            // wholly outside (or touching): no measure
    arcs->count = 0;
    return false;
  }
  const double beta = arc_cosine(gamma);
  arcs->intersect(alpha - beta, 2.0 * beta);
  return arcs->count > 0;
}

// The section's ellipse at excess path length delta: the spheroid's semi-axes a, b, the
// section's m1 (along a1) and m2 and its centre's offset yc along a1, and the terms the measure
// coefficients reuse. False where the plane misses (or only touches) the spheroid. On a sphere
// (h = 0, the confocal case) a = b = the radius r = delta / 2 and the section is the circle of
// radius sqrt(r^2 - dn^2) about the foot o: one square root instead of three.
struct SectionEllipse {
  double a, b, m1, m2, yc;
  double b2, s2, sd, d2;  // b^2, S^2, S and D^2 of the header's closed form
};

bool section_ellipse(const SectionSetup& s, double delta, SectionEllipse* e) {
  const double adn = std::abs(s.dn);
  if (s.sphere) {
    const double r = 0.5 * delta;
    const double d2 = (r - adn) * (r + adn);
    if (!(d2 > 0.0)) return false;
    const double d = std::sqrt(d2);
    *e = {r, r, d, d, 0.0, r * r, r * r, r, d2};
    return d > 0.0 && std::isfinite(d);
  }
  const double b2 = 0.25 * delta * (4.0 * s.h + delta);
  if (!(b2 > 0.0)) return false;
  const double s2 = b2 + s.h2un2;
  const double sd = std::sqrt(s2);
  const double d2 = (sd - adn) * (sd + adn);
  if (!(d2 > 0.0)) return false;
  const double b = std::sqrt(b2), d = std::sqrt(d2);
  const double a = s.h + 0.5 * delta;
  const double m2 = b * d / sd;
  const double m1 = a * m2 / sd;
  *e = {a, b, m1, m2, s.kappa / s2, b2, s2, sd, d2};
  return m2 > 0.0 && std::isfinite(m1);
}

}  // namespace

double area_below(const SectionSetup& s, double delta) {
  if (s.degenerate || !(delta > s.excess_min)) return 0.0;
  if (!(delta < s.excess_max)) return s.area;
  SectionEllipse e;
  if (!section_ellipse(s, delta, &e)) return 0.0;
  // The map (x, y) -> ((x - yc) / m1, y / m2) makes the ellipse the unit circle.
  double q[3][2];
  for (int i = 0; i < 3; ++i) {
    q[i][0] = (s.y[i][0] - e.yc) / e.m1;
    q[i][1] = s.y[i][1] / e.m2;
  }
  return std::min(s.area, e.m1 * e.m2 * triangle_disc_area(q, 1.0));
}

bool compute_section(const SectionSetup& s, double tau, EllipseSection* out) {
  return compute_section_excess(s, tau - 2.0 * s.h, out);
}

bool compute_section_excess(const SectionSetup& s, double delta, EllipseSection* out) {
  out->arcs.count = 0;
  out->tau = 2.0 * s.h + delta;
  if (s.degenerate) return false;
  // Early rejections: below the triangle's minimum nothing; at or above its maximum every vertex
  // is inside the spheroid (the exact minimum also covers the seed's "far side of a focus'
  // tangent plane" test, which is a weaker form of it).
  if (!(delta > s.excess_min) || !(delta < s.excess_max)) return false;
  SectionEllipse e;
  if (!section_ellipse(s, delta, &e)) return false;
  out->a = e.a;
  out->b = e.b;
  out->m1 = e.m1;
  out->m2 = e.m2;
  out->a1 = s.a1;
  out->a2 = s.a2;
  out->n = s.n;
  ArcSet& arcs = out->arcs;
  arcs.set_full();
  if (s.sphere) {
    // The general coefficients reduce to g = (d^2 + dn^2) / r = r, c = bc = 0, and each edge's
    // direction is the setup's (it does not depend on tau).
    out->centre = s.o;
    out->g = e.a;
    out->c = 0.0;
    out->bc = 0.0;
    for (int k = 0; k < 3; ++k)
      if (!cut_edge(e.m2 * s.en_norm[k], s.alpha[k], -s.ec[k], &arcs)) return false;
    return arcs.count > 0;
  }
  out->centre = s.o + e.yc * s.a1;
  const double s4 = e.s2 * e.s2;
  out->g = e.a * e.a * (e.d2 * e.s2 + e.b2 * s.dn * s.dn) / (s4 * e.sd);
  out->c = s.h2v2 * e.m2 * e.m2 / (e.s2 * e.sd);
  out->bc = 2.0 * e.a * s.kappa * e.m2 / s4;
  for (int k = 0; k < 3; ++k) {
    const double wx = e.m1 * s.en[k][0], wy = e.m2 * s.en[k][1];
    const double rho = std::sqrt(wx * wx + wy * wy);
    // Signed distance of the ellipse centre inside edge k, over the ellipse's "radius" there.
    if (!cut_edge(rho, std::atan2(wy, wx), s.en[k][0] * e.yc - s.ec[k], &arcs)) return false;
  }
  return arcs.count > 0;
}

Vec3 EllipseSection::tangent(double phi) const {
  return (-m1 * std::sin(phi)) * a1 + (m2 * std::cos(phi)) * a2;
}

double EllipseSection::speed(double cos_phi, double sin_phi) const {
  const double x = m1 * sin_phi, y = m2 * cos_phi;
  return std::sqrt(x * x + y * y);
}

double EllipseSection::measure_cos(double cp) const {
  return std::max(0.0, 0.5 * (g - c * cp * cp - bc * cp));
}

double EllipseSection::measure_integral(double phi0, double phi1) const {
  const double w = phi1 - phi0;
  const double cos2 = 0.5 * w + 0.25 * (std::sin(2.0 * phi1) - std::sin(2.0 * phi0));
  const double cos1 = std::sin(phi1) - std::sin(phi0);
  return std::max(0.0, 0.5 * (g * w - c * cos2 - bc * cos1));
}

double EllipseSection::area_rate() const {
  if (arcs.is_full()) return std::max(0.0, 0.5 * std::numbers::pi * (2.0 * g - c));
  // A sphere's measure is constant (c = bc = 0): the integral is g/2 per radian, no sines.
  if (c == 0.0 && bc == 0.0) return std::max(0.0, 0.5 * g * arcs.total_angle());
  double s = 0.0;
  for (int i = 0; i < arcs.count; ++i) {
    s += measure_integral(arcs.arcs[i].start, arcs.arcs[i].start + arcs.arcs[i].length);
  }
  return s;
}

namespace {

// Integral of sqrt(1 - e^2 cos^2 t) over [0, phi], any real phi: E(phi - pi/2, e) + E(pi/2, e),
// using cos(t) = -sin(t - pi/2) and the odd symmetry of E in its amplitude.
double cos_arc_integral(double phi, double e, double ecomplete) {
  constexpr double kPi = std::numbers::pi;
  const double t = phi - 0.5 * kPi;
  // Reduce to |amplitude| <= pi/2 explicitly: E(t + j pi) = E(t) + 2 j E(pi/2).
  const double j = std::round(t / kPi);
  const double r = t - j * kPi;
  return std::ellint_2(e, r) + 2.0 * j * ecomplete + ecomplete;
}

}  // namespace

double EllipseSection::arc_length() const {
  if (arcs.count == 0) return 0.0;
  const double ratio = m2 / m1;
  if (ratio >= 1.0 - 1e-15) return m1 * arcs.total_angle();
  // |x'(phi)| = m1 sqrt(1 - e^2 cos^2 phi), e^2 = 1 - (m2/m1)^2.
  const double e = std::sqrt((1.0 - ratio) * (1.0 + ratio));
  const double ec = std::comp_ellint_2(e);
  double s = 0.0;
  for (int i = 0; i < arcs.count; ++i) {
    const Arc& arc = arcs.arcs[i];
    s += cos_arc_integral(arc.start + arc.length, e, ec) - cos_arc_integral(arc.start, e, ec);
  }
  return m1 * std::max(0.0, s);
}

}  // namespace ellipsis
