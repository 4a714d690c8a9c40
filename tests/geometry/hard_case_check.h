// The checks every hard case and every fuzz configuration must pass.
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "geometry_test_util.h"

namespace ellipsis::test {

inline bool finite(const Vec3& v) { return v.allFinite(); }

// Checks one section at one tau: finite everything, points on the spheroid (relative to the
// scale) and inside the triangle. Returns the area rate (0 without a section).
inline double check_section_at(const Foci& f, const Triangle& tri, const SectionSetup& s,
                               double tau, double u) {
  EllipseSection sec;
  const bool ok = compute_section(s, tau, &sec);
  EXPECT_EQ(ok, sec.arcs.count > 0);
  if (!ok) return 0.0;
  const double scale = tau + tri.diameter();
  EXPECT_TRUE(std::isfinite(sec.m1) && std::isfinite(sec.m2) && finite(sec.centre));
  EXPECT_TRUE(std::isfinite(sec.g) && std::isfinite(sec.c) && std::isfinite(sec.bc));
  const double rate = sec.area_rate();
  EXPECT_TRUE(std::isfinite(rate) && rate >= 0.0);
  ArcSample smp;
  EXPECT_TRUE(sample_arcs(sec, u, &smp));
  EXPECT_TRUE(finite(smp.x) && std::isfinite(smp.weight()) && smp.weight() >= 0.0);
  EXPECT_NEAR(f.path_length(smp.x), tau, 1e-11 * scale);
  // Inside the triangle, to rounding of the scale (signed distances to the edge lines).
  const Vec3 c = tri.accurate_cross();
  const double cn = c.norm();
  const Vec3* p[3] = {&tri.p0, &tri.p1, &tri.p2};
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = *p[(i + 1) % 3] - *p[i];
    const double en = e.norm();
    if (en == 0.0) continue;
    const double dist = c.dot(e.cross(smp.x - *p[i])) / (cn * en);
    EXPECT_GE(dist, -1e-9 * scale);
  }
  EXPECT_TRUE(std::isfinite(estimate_contribution(sec, f.f1, f.f2)));
  return rate;
}

// Area identity plus point checks at a few taus.
inline double check_configuration(const Foci& f, const Triangle& tri, double tol = 1e-6) {
  static const AreaIntegrator q(12);
  const SectionSetup s = prepare_section(f, tri);
  EXPECT_TRUE(std::isfinite(s.range.min) && std::isfinite(s.range.max));
  for (double t : {0.01, 0.3, 0.5, 0.77, 0.999}) {
    check_section_at(f, tri, s, s.range.min + t * (s.range.max - s.range.min), t);
  }
  const double area = tri.area();
  if (!(area > 0.0)) return 0.0;
  const double got = q.integrate(f, tri, s, s.range.min, s.range.max, 1e-9 * area);
  const double err = std::abs(got - area) / area;
  EXPECT_LE(err, tol);
  return err;
}

}  // namespace ellipsis::test
