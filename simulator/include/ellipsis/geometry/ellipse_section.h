// Section of a spheroid with a triangle's plane, clipped to the triangle.
//
// Closed form used here (our derivation, checked against brute force in the tests). Write the
// spheroid as |x - c|^2 - k^2 ((x - c).u)^2 = b^2 (k = h / a). For a plane with unit normal n,
// signed offset dn = n.(p - c) and un = u.n, v = u - un n (in-plane part of the axis), let
//   S^2 = b^2 + h^2 un^2          (the squared support distance of the spheroid along n),
//   D^2 = S^2 - dn^2              (> 0 iff the plane cuts the spheroid: the early rejection).
// The section is the ellipse
//   x(phi) = O + m1 cos(phi) A1 + m2 sin(phi) A2,
//   A1 = v / |v|, A2 = n x A1, m1 = a b D / S^2, m2 = b D / S,
//   O = c + dn n + (h^2 dn un |v| / S^2) A1,
// so the axes do not depend on tau (the supplementary's d theta / d tau term vanishes) and no
// eigen-decomposition or subtraction of nearly equal terms is needed. Differentiating in tau
// (a = tau / 2, dn, un, v fixed) gives the area measure in (tau, phi) in closed form:
//   dA = M(phi) dtau dphi,  M(phi) = (G - C cos^2 phi - B cos phi) / 2,
//   G = a^2 (D^2 S^2 + b^2 dn^2) / S^5,  C = h^2 |v|^2 m2^2 / S^3,  B = 2 a h^2 dn un |v| m2 / S^4,
// which is bounded and smooth even at tangency, where the coarea factor 1 / |P(w1 + w2)| of the
// seed notes diverges (M = |x'(phi)| / |P(w1 + w2)|, tested). Sphere: M = a / 2.
//
// Clipping: edge e (inward unit normal n_e) keeps phi with rho_e cos(phi - alpha_e) >= -delta_e,
// one arc per edge; the arcs of the three edges are intersected (ArcSet).
#pragma once

#include <cmath>

#include "ellipsis/geometry/arc_set.h"
#include "ellipsis/geometry/path_length.h"
#include "ellipsis/geometry/spheroid.h"
#include "ellipsis/geometry/triangle.h"

namespace ellipsis {

// The widening of SectionSetup's excess window, in ulp of the configuration's scale. The
// fuzz (10^6 cases) finds no measure beyond 4 ulp; 64 leaves a margin for inputs it missed.
inline constexpr double kRangeMargin = 64.0;

// Everything about one (foci pair, triangle) that does not depend on tau. Build it once per
// candidate triangle (e.g. per time bin), then call compute_section for every sampled tau.
struct SectionSetup {
  // Zero or numerically zero area (2 area / diameter^2 < 1e-13, i.e. the plane is undetermined
  // by the rounding of the edges): never a section.
  bool degenerate = true;
  Vec3 n = Vec3::UnitZ();                       // unit normal (right-handed with the vertex order)
  Vec3 a1 = Vec3::UnitX(), a2 = Vec3::UnitY();  // in-plane frame: the ellipse's axes
  Vec3 o = Vec3::Zero();  // foot of the spheroid centre on the plane (frame origin)
  double dn = 0.0;        // n.(o - c)
  double h = 0.0;         // half focal distance
  double h2un2 = 0.0;     // h^2 un^2
  double h2v2 = 0.0;      // h^2 |v|^2
  double kappa = 0.0;     // h^2 dn un |v|
  double en[3][2] = {};   // inward unit edge normals in the (a1, a2) frame (edge i: p_i -> p_i+1)
  double ec[3] = {};      // en_i . y_i (y_i = frame coordinates of vertex i)
  double y[3][2] = {};    // the vertices' frame coordinates (relative to o)
  // Sphere (h = 0): the section is a circle (m1 = m2), so each edge's clipping direction
  // atan2(en_i) and |en_i| do not depend on tau; kept here to save an atan2 and a sqrt per edge.
  bool sphere = false;
  double alpha[3] = {}, en_norm[3] = {};
  PathLengthRange range;  // exact path-length range over the triangle
  // The same range as excess path length delta = tau - |f1 - f2| (>= 0), computed without
  // cancellation (Foci::excess) and widened on both sides by kRangeMargin ulp of the scale
  // range.max + |centre| (clamped at 0 below): a window that contains every tau where the
  // section can have measure. compute_section rejects outside it.
  double excess_min = 0.0, excess_max = 0.0;
  double area = 0.0;
};

SectionSetup prepare_section(const Foci& foci, const Triangle& tri);
// The same with the triangle's accurate_cross() at hand (PathLengthBvh::slot_cross).
SectionSetup prepare_section(const Foci& foci, const Triangle& tri, const Vec3& cross);

// The part of a triangle's setup with a sphere (f1 = f2, the confocal case) that depends on the
// triangle alone: on a sphere the section is a circle, so the frame can be any in-plane pair of
// axes (prepare_section takes the longest edge's direction), and the edge normals' directions in
// it, each edge's clipping angle included, do not depend on the centre. A scene keeps its
// triangles' frames (render/ellipsoidal_connection.h), and a scan point's setup of a triangle is
// then the centre's offsets alone: on the bunny the three atan2 and the plane's normal were most
// of a picked triangle's setup.
struct SphereSectionFrame {
  bool degenerate = true;  // as SectionSetup::degenerate
  double area = 0.0;
  Vec3 n = Vec3::UnitZ(), a1 = Vec3::UnitX(), a2 = Vec3::UnitY();
  double en[3][2] = {};                   // inward unit edge normals in (a1, a2)
  double alpha[3] = {}, en_norm[3] = {};  // their directions' angles and lengths
};
SphereSectionFrame sphere_section_frame(const Triangle& tri);

// prepare_section for the sphere about foci.f1 (foci.h == 0) from the triangle's frame and its
// exact range (sphere_path_length_range(foci.f1, tri), which a culling query has already
// computed): the same setup, without recomputing either.
SectionSetup prepare_sphere_section(const Foci& foci, const Triangle& tri,
                                    const SphereSectionFrame& frame, const PathLengthRange& range);

// One ellipse section at one tau, with its arcs inside the triangle.
struct EllipseSection {
  double tau = 0.0, a = 0.0, b = 0.0;
  Vec3 centre = Vec3::Zero();
  Vec3 a1 = Vec3::UnitX(), a2 = Vec3::UnitY(), n = Vec3::UnitZ();
  double m1 = 0.0, m2 = 0.0;          // semi-axes along a1, a2 (m1 >= m2)
  double g = 0.0, c = 0.0, bc = 0.0;  // measure coefficients (G, C, B above)
  ArcSet arcs;

  Vec3 point(double phi) const { return point(std::cos(phi), std::sin(phi)); }
  Vec3 tangent(double phi) const;                                                 // dx / dphi
  double speed(double phi) const { return speed(std::cos(phi), std::sin(phi)); }  // dl / dphi
  // Area per unit tau per unit phi: dA = measure(phi) dtau dphi. Never negative.
  double measure(double phi) const { return measure_cos(std::cos(phi)); }
  // The same from cos(phi) and sin(phi), for callers that need several of them at one phi.
  Vec3 point(double cos_phi, double sin_phi) const {
    return centre + (m1 * cos_phi) * a1 + (m2 * sin_phi) * a2;
  }
  double speed(double cos_phi, double sin_phi) const;
  double measure_cos(double cos_phi) const;
  // Integral of measure over [phi0, phi1] (closed form).
  double measure_integral(double phi0, double phi1) const;
  // d(area of the triangle with path length <= tau) / dtau: the measure integrated over arcs.
  double area_rate() const;
  // Total length of the arcs (incomplete elliptic integrals of the second kind).
  double arc_length() const;
  double total_angle() const { return arcs.total_angle(); }
};

// Fills *out and returns true when the section has positive measure inside the triangle at tau;
// returns false (out->arcs.count == 0) otherwise. Never throws; never produces NaN/Inf for
// finite input. Cases the arithmetic cannot resolve (tau within rounding of a tangency) are
// reported as "no section"; the measure so lost is bounded by area_rate * (a few ulp of the
// scene scale), far below 1e-9 of the triangle area (see the README section).
bool compute_section(const SectionSetup& setup, double tau, EllipseSection* out);

// The area of the triangle whose excess path length is at most delta: 0 below the setup's
// window, its area above it, and in between the area inside the section's ellipse, exactly
// (geometry/disc_area.h after the map that makes the ellipse a unit circle). Its derivative in
// delta is EllipseSection::area_rate (tested); the difference at two bin edges is the
// triangle's area in the bin.
double area_below(const SectionSetup& setup, double delta);

// The same with the excess path length delta = tau - |f1 - f2| as input. Needles are resolved
// to full relative precision this way (b^2 = delta (4h + delta) / 4 has no cancellation): a
// focal segment lying in the triangle's plane puts an area ~ h^2 sqrt(eps) of the triangle
// within one ulp of tau = 2h, which only the excess form can sample. compute_section(tau) is
// compute_section_excess(tau - 2h).
bool compute_section_excess(const SectionSetup& setup, double delta, EllipseSection* out);

// Convenience for tests and one-off use: prepare + compute.
inline bool compute_section(const Foci& foci, const Triangle& tri, double tau,
                            EllipseSection* out) {
  return compute_section(prepare_section(foci, tri), tau, out);
}

}  // namespace ellipsis
