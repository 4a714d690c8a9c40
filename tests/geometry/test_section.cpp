// The ellipse section and its clipped arcs against brute force, and the measure against finite
// differences and the coarea formula.
#include <gtest/gtest.h>

#include <random>

#include "ellipsis/geometry/closest_point.h"
#include "geometry_test_util.h"

namespace ellipsis {
namespace {

struct Config {
  Triangle tri;
  Foci foci;
  double tau;
};

// Random triangle and foci with tau strictly inside the triangle's path-length range.
Config random_config(std::mt19937_64& rng, bool sphere) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Config c;
  c.tri = {test::random_in_cube(rng, 1.0), test::random_in_cube(rng, 1.0),
           test::random_in_cube(rng, 1.0)};
  const Vec3 f1 = test::random_in_cube(rng, 1.2);
  c.foci = Foci(f1, sphere ? f1 : test::random_in_cube(rng, 1.2));
  const PathLengthRange r = path_length_range(c.foci.f1, c.foci.f2, c.tri);
  c.tau = r.min + (r.max - r.min) * (0.02 + 0.96 * u(rng));
  return c;
}

// Barycentric coordinates of x (assumed in the plane) in tri.
Eigen::Vector3d barycentric(const Triangle& t, const Vec3& x) {
  const Vec3 c = t.cross();
  const double a2 = c.squaredNorm();
  const double l1 = c.dot((t.p2 - t.p1).cross(x - t.p1)) / a2;
  const double l2 = c.dot((t.p0 - t.p2).cross(x - t.p2)) / a2;
  return Eigen::Vector3d(l1, l2, 1.0 - l1 - l2);
}

bool phi_in_arcs(const ArcSet& arcs, double phi, double tol) {
  if (arcs.is_full()) return true;
  for (int i = 0; i < arcs.count; ++i) {
    const double d = ArcSet::wrap(phi - arcs.arcs[i].start + tol);
    if (d <= arcs.arcs[i].length + 2.0 * tol) return true;
  }
  return false;
}

TEST(Section, ArcPointsSatisfyPathLengthAndLieInTriangle) {
  std::mt19937_64 rng(10);
  int with_arcs = 0;
  for (int i = 0; i < 2000; ++i) {
    const Config c = random_config(rng, i % 2 == 0);
    EllipseSection sec;
    if (!compute_section(c.foci, c.tri, c.tau, &sec)) continue;
    ++with_arcs;
    for (int a = 0; a < sec.arcs.count; ++a) {
      for (int k = 0; k <= 16; ++k) {
        const double phi = sec.arcs.arcs[a].start + sec.arcs.arcs[a].length * k / 16.0;
        const Vec3 x = sec.point(phi);
        ASSERT_NEAR(c.foci.path_length(x), c.tau, 1e-12 * c.tau) << i;
        ASSERT_NEAR(sec.n.dot(x - c.tri.p0), 0.0, 1e-12) << i;
        const Eigen::Vector3d l = barycentric(c.tri, x);
        ASSERT_GE(l.minCoeff(), -1e-9) << i;
      }
    }
  }
  EXPECT_GT(with_arcs, 1500);
}

// Completeness: every point of the triangle on the level set L = tau (found by Newton from dense
// points with L close to tau) is on one of the arcs.
TEST(Section, DenseLevelSetPointsLieOnArcs) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    const Config c = random_config(rng, i % 3 == 0);
    EllipseSection sec;
    const bool has = compute_section(c.foci, c.tri, c.tau, &sec);
    const Vec3 n = c.tri.normal();
    const double eps = 2e-3 * c.tau;
    for (int k = 0; k < 8000; ++k) {
      double b1 = u(rng), b2 = u(rng);
      if (b1 + b2 > 1.0) {
        b1 = 1.0 - b1;
        b2 = 1.0 - b2;
      }
      Vec3 x = c.tri.at(b1, b2);
      if (std::abs(c.foci.path_length(x) - c.tau) > eps) continue;
      for (int it = 0; it < 30; ++it) {  // in-plane Newton onto L = tau
        const Vec3 g = (x - c.foci.f1).normalized() + (x - c.foci.f2).normalized();
        const Vec3 pg = g - g.dot(n) * n;
        x -= (c.foci.path_length(x) - c.tau) * pg / pg.squaredNorm();
      }
      if (std::abs(c.foci.path_length(x) - c.tau) > 1e-13) continue;
      if (barycentric(c.tri, x).minCoeff() < 1e-7) continue;  // keep clear of the edges
      ASSERT_TRUE(has) << i;
      const Vec3 r = x - sec.centre;
      const double phi = std::atan2(r.dot(sec.a2) / sec.m2, r.dot(sec.a1) / sec.m1);
      ASSERT_LE((sec.point(phi) - x).norm(), 1e-9) << i;
      ASSERT_TRUE(phi_in_arcs(sec.arcs, phi, 1e-9)) << i << " phi " << phi;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
}

// Total arc length against a dense polyline of the ellipse kept where it is inside the triangle.
TEST(Section, ArcLengthMatchesDensePolyline) {
  std::mt19937_64 rng(12);
  for (int i = 0; i < 300; ++i) {
    const Config c = random_config(rng, i % 2 == 0);
    EllipseSection sec;
    if (!compute_section(c.foci, c.tri, c.tau, &sec)) continue;
    constexpr int kN = 60000;
    double len = 0.0;
    Vec3 prev = sec.point(0.0);
    bool prev_in = barycentric(c.tri, prev).minCoeff() >= 0.0;
    for (int k = 1; k <= kN; ++k) {
      const Vec3 x = sec.point(2.0 * std::numbers::pi * k / kN);
      const bool in = barycentric(c.tri, x).minCoeff() >= 0.0;
      if (in && prev_in) len += (x - prev).norm();
      prev = x;
      prev_in = in;
    }
    const double step = 2.0 * std::numbers::pi * sec.m1 / kN;
    ASSERT_NEAR(sec.arc_length(), len, 1e-7 * sec.arc_length() + 8.0 * step) << i;
  }
}

// Measure M = dA / (dtau dphi) against central finite differences of x(tau, phi).
TEST(Section, MeasureMatchesFiniteDifferences) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const Config c = random_config(rng, i % 4 == 0);
    const SectionSetup s = prepare_section(c.foci, c.tri);
    EllipseSection sec, sp, sm;
    if (!compute_section(s, c.tau, &sec)) continue;
    const double h = 1e-5 * c.tau;
    // Finite differences only need the ellipse itself, not the arcs: compute unclipped sections.
    SectionSetup wide = s;
    wide.range = {0.0, 1e300};
    for (int e = 0; e < 3; ++e) wide.ec[e] = -1e300;
    if (!compute_section(wide, c.tau + h, &sp) || !compute_section(wide, c.tau - h, &sm)) continue;
    for (int k = 0; k < 8; ++k) {
      const double phi = 2.0 * std::numbers::pi * u(rng);
      const Vec3 xt = (sp.point(phi) - sm.point(phi)) / (2.0 * h);
      const Vec3 xp = sec.tangent(phi);
      const double fd = std::abs(xt.cross(xp).dot(sec.n));
      ASSERT_NEAR(sec.measure(phi), fd, 1e-6 * (std::abs(fd) + sec.g)) << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 2000);
}

// The closed-form measure equals the coarea form |x'(phi)| / |P(w1 + w2)| of the seed notes.
TEST(Section, MeasureEqualsCoareaJacobianTimesSpeed) {
  std::mt19937_64 rng(14);
  for (int i = 0; i < 1000; ++i) {
    const Config c = random_config(rng, i % 4 == 0);
    EllipseSection sec;
    if (!compute_section(c.foci, c.tri, c.tau, &sec)) continue;
    for (int a = 0; a < sec.arcs.count; ++a) {
      const double phi = sec.arcs.arcs[a].start + 0.37 * sec.arcs.arcs[a].length;
      const double j = coarea_jacobian(c.foci.f1, c.foci.f2, sec.n, sec.point(phi));
      const double want = sec.speed(phi) * j;
      ASSERT_NEAR(sec.measure(phi), want, 1e-8 * want) << i;
    }
  }
}

// The closed-form integral of the measure over an arc against Gauss-Legendre.
TEST(Section, MeasureIntegralMatchesQuadrature) {
  std::mt19937_64 rng(15);
  const test::GaussLegendre gl(40);
  for (int i = 0; i < 500; ++i) {
    const Config c = random_config(rng, false);
    EllipseSection sec;
    if (!compute_section(c.foci, c.tri, c.tau, &sec)) continue;
    const Arc arc = sec.arcs.arcs[0];
    double q = 0.0;
    for (std::size_t k = 0; k < gl.x.size(); ++k) {
      q += gl.w[k] * sec.measure(arc.start + arc.length * gl.x[k]) * arc.length;
    }
    ASSERT_NEAR(sec.measure_integral(arc.start, arc.start + arc.length), q, 1e-12 * (q + sec.g));
  }
}

// The sphere's setup from the triangle's own frame (sphere_section_frame: the plane, the in-plane
// axes and the edges' clipping angles, made once per scene) against the spheroid's code path,
// which makes its frame from the vertices' offsets to the centre: foci 1e-9 apart give the same
// section to ~1e-9, so the area rate and the arcs' length agree to a small tolerance whatever
// the frame. Slivers and triangles far from the centre included. A frame whose edge normals or
// angles were wrong (an edge's inside flipped, an angle off by its sign) fails it.
TEST(Section, SphereFrameSetupAgreesWithTheNearlyConfocalSpheroid) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0;
  for (int i = 0; i < 3000; ++i) {
    Config c = random_config(rng, true);
    if (i % 3 == 1)
      c.tri.p2 = c.tri.p0 + (c.tri.p1 - c.tri.p0) * u(rng) + 1e-4 * test::random_in_cube(rng, 1.0);
    if (i % 3 == 2) {  // far from the centre
      const Vec3 shift = 20.0 * test::random_in_cube(rng, 1.0);
      c.tri = {c.tri.p0 + shift, c.tri.p1 + shift, c.tri.p2 + shift};
    }
    const PathLengthRange r = sphere_path_length_range(c.foci.f1, c.tri);
    c.tau = r.min + (r.max - r.min) * (0.02 + 0.96 * u(rng));
    const SectionSetup sphere =
        prepare_sphere_section(c.foci, c.tri, sphere_section_frame(c.tri), r);
    ASSERT_TRUE(sphere.sphere || sphere.degenerate);
    const Vec3 d = test::random_in_cube(rng, 1.0).normalized();
    const Foci near(c.foci.f1 - 0.5e-9 * d, c.foci.f1 + 0.5e-9 * d);
    EllipseSection a, b;
    const bool ha = compute_section(sphere, c.tau, &a);
    const bool hb = compute_section(near, c.tri, c.tau, &b);
    if (!ha || !hb) continue;
    ++compared;
    const double scale = sphere.area / (r.max - r.min);  // the mean area rate
    ASSERT_NEAR(a.area_rate(), b.area_rate(), 1e-5 * scale) << i;
    ASSERT_NEAR(a.arc_length(), b.arc_length(), 1e-5 * (a.arc_length() + b.arc_length()) + 1e-12)
        << i;
  }
  EXPECT_GT(compared, 2500);
}

}  // namespace
}  // namespace ellipsis
