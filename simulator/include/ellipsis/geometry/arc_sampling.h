// Sampling a point on a section's arcs, the measure that turns it into area, and the cheap
// contribution estimate the renderer uses to pick a triangle.
//
// Points are drawn uniformly in the ellipse's eccentric angle phi over the arcs (pdf_angle =
// 1 / total angle). That pdf is matched by the (tau, phi) measure M(phi) = dA / (dtau dphi),
// which is bounded and smooth (constant a/2 for the confocal sphere), so the Monte Carlo weight
// M / pdf_angle = M * total_angle stays bounded even at tangency. The equivalent per-length
// quantities (pdf_length = pdf_angle / |x'|, coarea J = 1 / |P(w1 + w2)|) are given as well:
// M / pdf_angle == J / pdf_length.
#pragma once

#include "ellipsis/geometry/ellipse_section.h"

namespace ellipsis {

struct ArcSample {
  Vec3 x = Vec3::Zero();
  double phi = 0.0;
  double pdf_angle = 0.0;  // per unit phi
  double measure = 0.0;    // dA / (dtau dphi) at x
  // dA / dtau per sample: the factor the integrand f(x) is multiplied by (Monte Carlo over the
  // arcs of dA/dtau-weighted quantities). Zero when there are no arcs. (The per-length forms,
  // with the arc's speed EllipseSection::speed, are left to callers that want them: the
  // renderer does not, and the speed's square root was 1 % of a 16-sample bunny render.)
  double weight() const { return pdf_angle > 0.0 ? measure / pdf_angle : 0.0; }
};

// u in [0, 1). Returns false (and a zero sample) if the section has no arcs. Deterministic.
bool sample_arcs(const EllipseSection& sec, double u, ArcSample* out);

// The coarea factor J(x) = 1 / |P (w1 + w2)| (P: projection onto the plane with unit normal n,
// w_i = (x - f_i) / |x - f_i|). Infinite at tangency; returned capped at 1e300 to stay finite.
double coarea_jacobian(const Vec3& f1, const Vec3& f2, const Vec3& n, const Vec3& x);

// Estimate of the integral over the arcs of |cos_1 cos_2| / (d1^2 d2^2) dA/dtau (cos_i between
// the triangle normal and the direction to focus i, d_i the distances): the arcs are cut into
// points_per_arc equal pieces (1..8), each weighted by its exact measure integral and evaluated
// at its midpoint. It is the expected size of this triangle's contribution per unit tau, the
// weight for picking it among candidates. Zero only when the integrand is identically zero on
// the plane (a focus lies in it), so picking by it is unbiased. Finite always.
double estimate_contribution(const EllipseSection& sec, const Vec3& f1, const Vec3& f2,
                             int points_per_arc = 2);

}  // namespace ellipsis
