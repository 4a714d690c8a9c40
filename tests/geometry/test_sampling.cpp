// The arc sampler against its pdf (chi-square), the unbiasedness of its weight, and the
// contribution estimate used for the renderer's triangle choice.
#include <gtest/gtest.h>

#include <random>

#include "geometry_test_util.h"

namespace ellipsis {
namespace {

// A section with several arcs: a large triangle cut by a sphere whose circle crosses all edges.
EllipseSection multi_arc_section(double tau, const Vec3& f2) {
  const Triangle tri{Vec3(-1.0, -0.6, 0.5), Vec3(1.0, -0.6, 0.5), Vec3(0.0, 1.1, 0.5)};
  EllipseSection sec;
  EXPECT_TRUE(compute_section(Foci(Vec3(0.0, 0.0, 0.0), f2), tri, tau, &sec));
  return sec;
}

// Upper critical value of chi-square with k degrees of freedom at tail 1e-6 (Wilson-Hilferty).
double chi2_critical(int k) {
  const double z = 4.75;
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

TEST(Sampling, ChiSquareOfAngleSamplerAgainstPdf) {
  const Vec3 foci2[3] = {Vec3(0, 0, 0), Vec3(0.3, -0.2, 0.1), Vec3(-0.5, 0.4, 0.3)};
  for (const Vec3& f2 : foci2) {
    const EllipseSection sec = multi_arc_section(1.9 + 0.5 * f2.norm(), f2);
    ASSERT_GE(sec.arcs.count, 2);
    constexpr int kBins = 720, kN = 400000;
    // Expected mass per phi bin: the pdf per unit phi (1 / total angle) integrated over the part
    // of the bin covered by arcs (computed by fine subdivision, independent of the sampler).
    std::vector<double> expect(kBins, 0.0);
    const double bw = 2.0 * std::numbers::pi / kBins;
    constexpr int kSub = 200;
    for (int b = 0; b < kBins; ++b) {
      for (int k = 0; k < kSub; ++k) {
        const double phi = (b + (k + 0.5) / kSub) * bw;
        // Inside the arcs iff the point is inside the triangle (barycentric sign test).
        const Vec3 x = sec.point(phi);
        const Triangle tri{Vec3(-1.0, -0.6, 0.5), Vec3(1.0, -0.6, 0.5), Vec3(0.0, 1.1, 0.5)};
        const Vec3 c = tri.cross();
        const bool in = c.dot((tri.p1 - tri.p0).cross(x - tri.p0)) >= 0 &&
                        c.dot((tri.p2 - tri.p1).cross(x - tri.p1)) >= 0 &&
                        c.dot((tri.p0 - tri.p2).cross(x - tri.p2)) >= 0;
        if (in) expect[b] += bw / kSub / sec.total_angle();
      }
    }
    std::vector<int> count(kBins, 0);
    std::mt19937_64 rng(20);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < kN; ++i) {
      ArcSample s;
      ASSERT_TRUE(sample_arcs(sec, u(rng), &s));
      ASSERT_NEAR(s.pdf_angle, 1.0 / sec.total_angle(), 1e-15);
      const int b = std::min(kBins - 1, static_cast<int>(ArcSet::wrap(s.phi) / bw));
      ++count[b];
    }
    double chi2 = 0.0;
    int dof = -1;
    for (int b = 0; b < kBins; ++b) {
      const double e = expect[b] * kN;
      if (e < 5.0) {
        ASSERT_LE(count[b], 30) << "samples where the pdf is ~0, bin " << b;
        continue;
      }
      chi2 += (count[b] - e) * (count[b] - e) / e;
      ++dof;
    }
    ASSERT_GT(dof, 10);
    EXPECT_LT(chi2, chi2_critical(dof)) << "dof " << dof;
  }
}

// E[g(x) * weight] = integral of g dA/dtau over the arcs, for a smooth test function g.
TEST(Sampling, WeightIsUnbiasedForAreaRate) {
  const EllipseSection sec = multi_arc_section(2.1, Vec3(0.3, -0.2, 0.1));
  auto g = [](const Vec3& x) { return 1.0 + x.x() * x.x() + 0.5 * x.y(); };
  const test::GaussLegendre gl(64);
  double want = 0.0, rate = 0.0;
  for (int a = 0; a < sec.arcs.count; ++a) {
    const Arc arc = sec.arcs.arcs[a];
    for (std::size_t k = 0; k < gl.x.size(); ++k) {
      const double phi = arc.start + arc.length * gl.x[k];
      want += gl.w[k] * arc.length * g(sec.point(phi)) * sec.measure(phi);
      rate += gl.w[k] * arc.length * sec.measure(phi);
    }
  }
  EXPECT_NEAR(rate, sec.area_rate(), 1e-12 * rate);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kN = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kN; ++i) {
    ArcSample s;
    sample_arcs(sec, u(rng), &s);
    const double v = g(s.x) * s.weight();
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / kN;
  const double sigma = std::sqrt(std::max(0.0, sum2 / kN - mean * mean) / kN);
  EXPECT_NEAR(mean, want, 5.0 * sigma + 1e-12);
}

TEST(Sampling, EstimateContributionConvergesToIntegral) {
  std::mt19937_64 rng(22);
  const test::GaussLegendre gl(64);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    const Triangle tri{test::random_in_cube(rng, 0.3) + Vec3(0, 0, 1.0),
                       test::random_in_cube(rng, 0.3) + Vec3(0, 0, 1.0),
                       test::random_in_cube(rng, 0.3) + Vec3(0, 0, 1.0)};
    const Vec3 f1 = test::random_in_cube(rng, 0.3), f2 = test::random_in_cube(rng, 0.3);
    const PathLengthRange r = path_length_range(f1, f2, tri);
    EllipseSection sec;
    if (!compute_section(Foci(f1, f2), tri, 0.5 * (r.min + r.max), &sec)) continue;
    double want = 0.0;
    for (int a = 0; a < sec.arcs.count; ++a) {
      const Arc arc = sec.arcs.arcs[a];
      for (std::size_t k = 0; k < gl.x.size(); ++k) {
        const double phi = arc.start + arc.length * gl.x[k];
        const Vec3 x = sec.point(phi);
        const double c1 = sec.n.dot((f1 - x).normalized()), c2 = sec.n.dot((f2 - x).normalized());
        want += gl.w[k] * arc.length * std::abs(c1 * c2) /
                ((x - f1).squaredNorm() * (x - f2).squaredNorm()) * sec.measure(phi);
      }
    }
    const double e8 = estimate_contribution(sec, f1, f2, 8);
    const double e1 = estimate_contribution(sec, f1, f2, 1);
    ASSERT_GT(e1, 0.0);
    ASSERT_NEAR(e8, want, 0.02 * want) << i;
    ASSERT_NEAR(e1, want, 0.5 * want) << i;
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // A focus in the triangle's plane: the integrand is identically zero there.
  const Triangle flat{Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(0, 1, 1)};
  EllipseSection sec;
  ASSERT_TRUE(compute_section(Foci(Vec3(0, 0, 1), Vec3(0, 0, 0)), flat, 2.0, &sec));
  EXPECT_EQ(estimate_contribution(sec, Vec3(0, 0, 1), Vec3(0, 0, 0)), 0.0);
}

}  // namespace
}  // namespace ellipsis
