// The ellipsoidal connection unit (render/ellipsoidal_connection.h): its sampler against its
// own density (chi-square over cells of the triangles), and that density against the area
// (the expected inv_pdf of a bin is the area of the scene whose path length lies in it, the
// expected g * inv_pdf the integral of g), for a sphere (f1 = f2), a spheroid, and a needle
// (a triangle just above the focal segment), and bins that start at a minimum inside a triangle
// or on an edge. These triangles are large against their distance, so every fine-modelled one
// takes tau from the measured-rate model (ellipsoidal_connection_rates.cpp); a small far triangle
// takes the tent, and its bin starting at an edge minimum below the tent's lowest vertex the
// rate model again. The area is computed independently by a fine midpoint grid in barycentric
// coordinates.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "ellipsis/geometry/ellipse_section.h"
#include "ellipsis/render/ellipsoidal_connection.h"

namespace ellipsis {
namespace {

double chi2_critical(int k) {  // upper critical value at tail 1e-6 (Wilson-Hilferty)
  const double z = 4.75, a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

struct Case {
  std::string name;
  Vec3 f1, f2;
  double tau0, tau1;   // the bin
  bool far = false;    // the far triangle (far_vertices) instead of the three near ones
  bool strip = false;  // the strip triangle (strip_vertices)
};

// Three triangles: a tilted quad (two triangles) and one more, all at z > 0.
std::vector<Vec3> vertices() {
  return {Vec3(-0.2, -0.1, 0.05), Vec3(0.25, -0.12, 0.15), Vec3(0.22, 0.2, 0.3),
          Vec3(-0.18, 0.18, 0.2), Vec3(0.3, 0.0, 0.4),     Vec3(0.5, 0.1, 0.25),
          Vec3(0.35, 0.3, 0.45)};
}
std::vector<std::array<std::uint32_t, 3>> faces() {
  return {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}};
}
// One triangle 2.7 cm across about 1 m from the origin: small against its distance, so the tent
// models it, with the path length's minimum on its first edge (at (0, 0, 1), 1e-4 below the
// edge's ends in a sphere's L = 2|x|) within the tent's tolerance of its lowest vertex: a bin
// starting there has its section born below the tent's lowest vertex, the tent triangle's case
// of the measured-rate model.
std::vector<Vec3> far_vertices() {
  return {Vec3(-0.01, 0.0, 1.0), Vec3(0.01, 0.0, 1.0), Vec3(0.0, 0.015, 1.02)};
}

// One triangle 2-3 cm across about 1 m from the origin, tilted so that path length rises along
// every edge: the strip sampler fits it (ellipsoidal_connection_strips.cpp). Its sphere's L = 2|x|
// at the vertices: 2.0, 2.0244, 2.0505; the spheroid's below: 2.0735, 2.0989, 2.1219.
std::vector<Vec3> strip_vertices() {
  return {Vec3(0.0, 0.0, 1.0), Vec3(0.02, 0.005, 1.012), Vec3(-0.004, 0.022, 1.025)};
}

PathLengthBvh case_bvh(const Case& cs) {
  if (cs.strip) return PathLengthBvh::from_mesh(strip_vertices(), {{0, 1, 2}});
  if (cs.far) return PathLengthBvh::from_mesh(far_vertices(), {{0, 1, 2}});
  return PathLengthBvh::from_mesh(vertices(), faces());
}

constexpr int kCells = 12;  // barycentric cells per triangle side

// Cell of barycentric (b1, b2): a kCells x kCells grid of the unit square, b1 + b2 <= 1.
int cell_of(double b1, double b2) {
  const int i = std::clamp(int(b1 * kCells), 0, kCells - 1);
  const int j = std::clamp(int(b2 * kCells), 0, kCells - 1);
  return i * kCells + j;
}

void barycentric(const Triangle& t, const Vec3& x, double* b1, double* b2) {
  const Vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0, d = x - t.p0;
  const double a = e1.dot(e1), b = e1.dot(e2), c = e2.dot(e2), p = d.dot(e1), q = d.dot(e2);
  const double det = a * c - b * b;
  *b1 = (c * p - b * q) / det;
  *b2 = (a * q - b * p) / det;
}

class Connection : public ::testing::TestWithParam<Case> {};

TEST_P(Connection, SamplerMatchesItsDensityAndTheArea) {
  const Case& cs = GetParam();
  const PathLengthBvh bvh = case_bvh(cs);
  const ConnectionMesh mesh(bvh);
  EllipsoidalConnection conn(mesh);
  const double dt = cs.tau1 - cs.tau0;
  const std::size_t n = conn.query(cs.f1, cs.f2, cs.tau0, dt, 0, 0);
  ASSERT_GT(n, 0u);
  for (std::size_t i = 0; i < n; ++i)  // unequal importances, one coarse tau model
    conn.set_importance(i, 1.0 + conn.triangle(i), conn.triangle(i) != 1);
  conn.build();
  ASSERT_GT(conn.bin_weight(0), 0.0);

  // Expected probability of every cell: the density integrated by a fine midpoint grid, and
  // the bin's area and the integral of g = |x|^2 by the same grid (independent of the kernel).
  const int ntri = int(bvh.size());
  constexpr int kSub = 64;  // midpoints per cell side
  std::vector<double> expect(std::size_t(ntri) * kCells * kCells, 0.0);
  double area = 0, g_integral = 0, mass = 0;
  for (int f = 0; f < ntri; ++f) {
    const Triangle& t = bvh.triangle(std::uint32_t(f));
    const double jac = 2.0 * t.area();  // dA per unit b1 db2
    constexpr int kGrid = kCells * kSub;
    const double h = 1.0 / kGrid;
    for (int i = 0; i < kGrid; ++i)
      for (int j = 0; i + j < kGrid; ++j) {
        // The cells on the hypotenuse (i + j + 1 = kGrid) are half inside the triangle: weight
        // 1/2 at the centroid of that half (their midpoint lies on the edge itself).
        const bool edge = i + j + 1 == kGrid;
        const double c = edge ? 1.0 / 3.0 : 0.5;
        const double b1 = (i + c) * h, b2 = (j + c) * h;
        const Vec3 x = t.at(b1, b2);
        const double L = (x - cs.f1).norm() + (x - cs.f2).norm();
        if (L < cs.tau0 || L >= cs.tau1) continue;
        const double da = jac * h * h * (edge ? 0.5 : 1.0);
        area += da;
        g_integral += x.squaredNorm() * da;
        const double p = conn.pdf(0, std::uint32_t(f), x) * da;
        expect[std::size_t(f) * kCells * kCells + cell_of(b1, b2)] += p;
        mass += p;
      }
  }
  ASSERT_GT(area, 0.0);
  EXPECT_NEAR(mass, 1.0, 0.02) << cs.name;

  constexpr int kN = 400000;
  std::vector<int> count(expect.size(), 0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double sum_w = 0, sum_w2 = 0, sum_g = 0, sum_g2 = 0;
  int misses = 0;
  for (int s = 0; s < kN; ++s) {
    ConnectionSample smp;
    if (!conn.sample(0, u(rng), u(rng), &smp)) {
      ++misses;
      continue;
    }
    const Triangle& t = bvh.triangle(smp.triangle);
    EXPECT_NEAR((smp.x - cs.f1).norm() + (smp.x - cs.f2).norm(), smp.tau, 1e-9);
    ASSERT_GE(smp.tau, cs.tau0 - 1e-12);
    ASSERT_LE(smp.tau, cs.tau1 + 1e-12);
    double b1, b2;
    barycentric(t, smp.x, &b1, &b2);
    ++count[std::size_t(smp.triangle) * kCells * kCells + cell_of(b1, b2)];
    // inv_pdf is the reciprocal of the density at the sample.
    EXPECT_NEAR(smp.inv_pdf * conn.pdf(0, smp.triangle, smp.x), 1.0, 1e-6);
    sum_w += smp.inv_pdf;
    sum_w2 += smp.inv_pdf * smp.inv_pdf;
    const double g = smp.x.squaredNorm() * smp.inv_pdf;
    sum_g += g;
    sum_g2 += g * g;
  }
  EXPECT_LT(misses, kN / 10000) << cs.name;
  double chi2 = 0;
  int dof = -1;
  for (std::size_t c = 0; c < expect.size(); ++c) {
    const double e = expect[c] * kN;
    if (e < 5.0) {
      EXPECT_LE(count[c], 30) << cs.name << " cell " << c;
      continue;
    }
    chi2 += (count[c] - e) * (count[c] - e) / e;
    ++dof;
  }
  ASSERT_GT(dof, 20) << cs.name;
  EXPECT_LT(chi2, chi2_critical(dof)) << cs.name << " dof " << dof;
  // Unbiasedness: E[inv_pdf] = area in the bin, E[g inv_pdf] = integral of g (5 sigma, plus
  // the grid's own error, about 1e-3 of the area at this resolution).
  const double mw = sum_w / kN, sw = std::sqrt((sum_w2 / kN - mw * mw) / kN);
  const double mg = sum_g / kN, sg = std::sqrt((sum_g2 / kN - mg * mg) / kN);
  EXPECT_NEAR(mw, area, 5 * sw + 2e-3 * area) << cs.name;
  EXPECT_NEAR(mg, g_integral, 5 * sg + 2e-3 * g_integral) << cs.name;
  std::printf("%s: chi2 %.1f (dof %d), area %.6g vs %.6g +- %.2g\n", cs.name.c_str(), chi2, dof, mw,
              area, sw);
}

INSTANTIATE_TEST_SUITE_P(
    Foci, Connection,
    ::testing::Values(
        Case{"sphere", Vec3(0, 0, 0), Vec3(0, 0, 0), 0.62, 0.72},
        Case{"spheroid", Vec3(-0.3, 0.1, 0), Vec3(0.2, -0.1, 0), 0.85, 0.95},
        Case{"needle", Vec3(-0.6, 0.0, 0), Vec3(0.6, 0.0, 0), 1.2, 1.23},
        // Bins that start below a minimum inside a triangle (the focus 0.3 below
        // the first triangle's centroid: L >= 0.59994 there) and on an edge (both
        // triangles of the quad, L >= 0.79826 and 0.82551; the spheroid's 0.83645
        // and 0.85649): the measured-rate model's square-root start.
        Case{"sphere_interior_minimum", Vec3(0.1542, 0.1226, -0.0963),
             Vec3(0.1542, 0.1226, -0.0963), 0.595, 0.65},
        Case{"sphere_edge_minimum", Vec3(0, 0, -0.3), Vec3(0, 0, -0.3), 0.79, 0.85},
        Case{"spheroid_edge_minimum", Vec3(-0.1, 0, -0.3), Vec3(0.1, 0.05, -0.3), 0.83, 0.89},
        // The far triangle's bins from just below its minimum (sphere: L >= 2,
        // its vertices 2.0001 and 2.0402; the spheroid's foci 10 cm apart:
        // L >= 2.0025, its vertices 2.0026 and 2.0427).
        Case{"sphere_tent_edge_minimum", Vec3(0, 0, 0), Vec3(0, 0, 0), 1.9995, 2.012, true},
        Case{"spheroid_tent_edge_minimum", Vec3(-0.05, 0, 0), Vec3(0.05, 0, 0), 2.002, 2.015, true},
        // The strip triangle: a bin across its middle level (both of a line's levels found),
        // one from below its minimum, one past its maximum, one holding all of it; the
        // spheroid's across its middle.
        Case{"strip_sphere_middle", Vec3(0, 0, 0), Vec3(0, 0, 0), 2.01, 2.03, false, true},
        Case{"strip_sphere_first", Vec3(0, 0, 0), Vec3(0, 0, 0), 1.995, 2.02, false, true},
        Case{"strip_sphere_last", Vec3(0, 0, 0), Vec3(0, 0, 0), 2.035, 2.06, false, true},
        Case{"strip_sphere_whole", Vec3(0, 0, 0), Vec3(0, 0, 0), 1.99, 2.06, false, true},
        Case{"strip_spheroid_middle", Vec3(-0.3, 0.1, 0), Vec3(0.2, -0.1, 0), 2.085, 2.11, false,
             true}),
    [](const auto& test) { return test.param.name; });

// The strip sampler's density by area is the same on every line of its parametrization to
// within the path length's curvature over the triangle: one triangle's samples in a bin all carry
// nearly the same inv_pdf (here within 1 %), where a tau from the tent or the measured rates with
// a point on that tau's section carried the ratio of the true area density in tau to the model's
// (with ConnectionMesh::strips off the same bins spread 7-1500x more: 2.6 %, 10x, 3.9 %). Both
// means are the exact area in the bin.
TEST(ConnectionStrips, OneTrianglesSamplesCarryNearlyTheSameWeight) {
  for (const auto& [f1, f2, tau0, tau1] :
       {std::tuple{Vec3(0, 0, 0), Vec3(0, 0, 0), 2.01, 2.03},
        std::tuple{Vec3(0, 0, 0), Vec3(0, 0, 0), 1.995, 2.015},
        std::tuple{Vec3(-0.3, 0.1, 0), Vec3(0.2, -0.1, 0), 2.085, 2.11}}) {
    const PathLengthBvh bvh = PathLengthBvh::from_mesh(strip_vertices(), {{0, 1, 2}});
    double spread[2];
    for (const bool strips : {true, false}) {
      ConnectionMesh mesh(bvh);
      mesh.strips = strips;
      EllipsoidalConnection conn(mesh);
      ASSERT_EQ(conn.query(f1, f2, tau0, tau1 - tau0, 0, 0), 1u);
      conn.set_importance(0, 1.0, true);
      conn.build();
      std::mt19937_64 rng(3);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      double lo = 1e300, hi = 0.0, sum = 0.0, sum2 = 0.0;
      constexpr int kN = 20000;
      for (int s = 0; s < kN; ++s) {
        ConnectionSample smp;
        if (!conn.sample(0, u(rng), u(rng), &smp)) continue;
        lo = std::min(lo, smp.inv_pdf);
        hi = std::max(hi, smp.inv_pdf);
        sum += smp.inv_pdf;
        sum2 += smp.inv_pdf * smp.inv_pdf;
      }
      ASSERT_GT(lo, 0.0);
      spread[strips ? 0 : 1] = hi / lo - 1.0;
      // E[inv_pdf] is the exact area in the bin (area_below at its ends), 5 standard errors.
      const SectionSetup st = prepare_section(Foci(f1, f2), bvh.triangle(0));
      const double area = area_below(st, tau1 - 2.0 * st.h) - area_below(st, tau0 - 2.0 * st.h);
      const double mean = sum / kN, se = std::sqrt((sum2 / kN - mean * mean) / kN);
      EXPECT_NEAR(mean, area, 5.0 * se) << strips << " " << tau0;
    }
    std::printf("inv_pdf spread: strips %.2e, without %.2e\n", spread[0], spread[1]);
    EXPECT_LT(spread[0], 0.01);
    EXPECT_GT(spread[1], 4.0 * spread[0]);
  }
}

// The strips' vertex order is a stable sort of the three values: every pattern of ties and
// orders of three values drawn from {0, 1, 2}, against std::stable_sort of the indices.
TEST(ConnectionStrips, VertexOrderIsTheStableSort) {
  for (int code = 0; code < 27; ++code) {
    const std::array<double, 3> d = {double(code % 3), double(code / 3 % 3), double(code / 9)};
    std::array<int, 3> want = {0, 1, 2};
    std::stable_sort(want.begin(), want.end(), [&](int a, int b) { return d[a] < d[b]; });
    const std::uint8_t got = EllipsoidalConnection::vertex_order(d);
    EXPECT_EQ(got, std::uint8_t(want[0] | (want[1] << 2) | (want[2] << 4)))
        << d[0] << " " << d[1] << " " << d[2];
  }
}

}  // namespace
}  // namespace ellipsis

namespace ellipsis {
namespace {

// Culling (ellipsoidal_connection.h): the query keeps exactly the triangles whose range meets
// the window and that the rule keeps, checked triangle by triangle against a brute force with
// the planes' sides computed here. Two tetrahedra: one closed (outward), one missing a face
// (open: only the opaque rule applies to it).
TEST(ConnectionCulling, QueryKeepsExactlyTheFacesTheRuleKeeps) {
  std::vector<Vec3> v;
  std::vector<std::array<std::uint32_t, 3>> f;
  for (const double x : {-0.1, 0.15}) {
    const std::uint32_t b = std::uint32_t(v.size());
    for (const Vec3& p : {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0, 0.1, 0), Vec3(0, 0, 0.1)})
      v.push_back(p + Vec3(x, 0.02, 0.5));
    for (const auto& t : {std::array<std::uint32_t, 3>{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}})
      f.push_back({b + t[0], b + t[1], b + t[2]});
  }
  f.pop_back();  // the second tetrahedron is open
  const std::vector<std::int8_t> side{1, 1, 1, 1, 0, 0, 0};
  const PathLengthBvh bvh = PathLengthBvh::from_mesh(v, f);
  const ConnectionMesh mesh(bvh, side);
  EllipsoidalConnection conn(mesh);
  const double dt = 0.01;
  int culled_back = 0, culled_opaque = 0;
  for (const auto& [f1, f2] :
       {std::pair{Vec3(0, 0, 0), Vec3(0, 0, 0)}, std::pair{Vec3(-0.4, 0.3, 0), Vec3(0.3, -0.2, 0)},
        std::pair{Vec3(0.05, 0.3, 0.52), Vec3(0.05, 0.3, 0.52)}}) {
    for (const Culling culling : {Culling::None, Culling::OppositeSides, Culling::BackFaces}) {
      const std::size_t n = conn.query(f1, f2, 0.0, dt, 0, 400, culling);
      std::vector<std::uint32_t> got;
      for (std::size_t i = 0; i < n; ++i) got.push_back(conn.triangle(i));
      std::sort(got.begin(), got.end());
      std::vector<std::uint32_t> want;
      for (std::uint32_t id = 0; id < f.size(); ++id) {
        const Triangle t{v[f[id][0]], v[f[id][1]], v[f[id][2]]};
        const double h1 = t.normal().dot(f1 - t.p0), h2 = t.normal().dot(f2 - t.p0);
        const bool opaque = h1 * h2 > 0, front = h1 > 0 && h2 > 0;
        bool keep = culling == Culling::None || opaque;
        if (culling == Culling::BackFaces && side[id] != 0) keep = front;
        if (culling == Culling::BackFaces && side[id] != 0 && opaque && !front) ++culled_back;
        if (culling == Culling::OppositeSides && !opaque) ++culled_opaque;
        if (keep && path_length_range(f1, f2, t).meets(0.0, 4.01)) want.push_back(id);
      }
      EXPECT_EQ(got, want) << int(culling);
    }
  }
  // The foci were placed so that each rule has something to skip.
  EXPECT_GT(culled_back, 0);
  EXPECT_GT(culled_opaque, 0);
}

}  // namespace
}  // namespace ellipsis

namespace ellipsis {
namespace {

// A small triangle's pick weights across its bins (render/ellipsoidal_connection.h: the area
// share of the bubble under the interpolant, render/bulge_cdf.h, times small_patch_falloff) against
// the bins' true shares of a confocal three-bounce integrand, f = (z / r)^2 (n.x / r)^2 / r^4 for a
// focus at the origin on a wall facing +z (the wall's and the triangle's cosines over the two
// segments), integrated over the triangle by a fine midpoint grid; and the bins' exact area shares
// (what a perfect area model without the fall would give) against the same truth. 24 random
// triangles, 2-4 cm across, 0.5-1 m away, tilted at random, facing the focus at cosines 0.2-0.8 (so
// that the path length's minimum is at a vertex, where the tent fits), bins of 5 mm. The tent
// triangles' pick weights per bin against the integrand's share of each bin (brute force on a fine
// grid), at 5 mm bins (spans of a few bins) and at 0.5 mm (spans of tens, across the chunks of 16
// bins EllipsoidalConnection::tent_bins works in): mean relative L2 of the shares.
std::pair<double, double> tent_share_errors(double dt, int grid) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double err_model = 0, err_area = 0;
  int tents = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Vec3 dir = Vec3(0.6 * (u(rng) - 0.5), 0.6 * (u(rng) - 0.5), 1.0).normalized();
    const Vec3 c = (0.5 + 0.5 * u(rng)) * dir;
    Vec3 n;
    do {
      n = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
      if (n.dot(c) > 0) n = -n;
    } while (-n.dot(c.normalized()) < 0.2 || -n.dot(c.normalized()) > 0.8);
    const Vec3 a = n.unitOrthogonal(), b = n.cross(a);
    const double size = 0.02 + 0.02 * u(rng);
    std::vector<Vec3> v;
    for (int k = 0; k < 3; ++k) {
      const double phi = 2.0 * std::numbers::pi / 3.0 * k + 0.5 * u(rng);  // about equilateral
      v.push_back(c + 0.5 * size * (std::cos(phi) * a + std::sin(phi) * b));
    }
    const PathLengthBvh bvh = PathLengthBvh::from_mesh(v, {{0, 1, 2}});
    const ConnectionMesh mesh(bvh);
    EllipsoidalConnection conn(mesh);
    const Triangle& t = bvh.triangle(0);
    const PathLengthRange r = path_length_range(Vec3::Zero(), Vec3::Zero(), t);
    const int k0 = int(std::floor(r.min / dt)), k1 = int(std::floor(r.max / dt));
    if (conn.query(Vec3::Zero(), Vec3::Zero(), 0.0, dt, k0, k1) != 1u) {
      ADD_FAILURE() << "trial " << trial << ": the query misses the triangle";
      continue;
    }
    conn.set_importance(0, 1.0);
    conn.build();
    const int nb = k1 - k0 + 1;
    std::vector<double> truth(nb, 0.0), area(nb, 0.0);
    const double h = 1.0 / grid;
    for (int i = 0; i < grid; ++i)
      for (int j = 0; i + j < grid; ++j) {
        const bool edge = i + j + 1 == grid;
        const double w = edge ? 0.5 : 1.0, o = edge ? 1.0 / 3.0 : 0.5;
        const Vec3 x = t.at((i + o) * h, (j + o) * h);
        const double rr = x.norm(), cz = x.z() / rr, cn = t.normal().dot(x) / rr;
        const int k = std::clamp(int(std::floor(2.0 * rr / dt)) - k0, 0, nb - 1);
        truth[k] += w * cz * cz * cn * cn / (rr * rr * rr * rr);
        area[k] += w;
      }
    double st = 0, sa = 0, sm = 0;
    for (int k = 0; k < nb; ++k) {
      st += truth[k];
      sa += area[k];
      sm += conn.bin_weight(k0 + k);
    }
    double dm = 0, da = 0, tt = 0;
    for (int k = 0; k < nb; ++k) {
      const double tk = truth[k] / st;
      dm += std::pow(conn.bin_weight(k0 + k) / sm - tk, 2);
      da += std::pow(area[k] / sa - tk, 2);
      tt += tk * tk;
    }
    err_model += std::sqrt(dm / tt);
    err_area += std::sqrt(da / tt);
    ++tents;
  }
  err_model /= tents;
  err_area /= tents;
  std::printf(
      "%g m bins' shares against the integrand's: model %.4f, exact area %.4f (%d triangles)\n", dt,
      err_model, err_area, tents);
  return {err_model, err_area};
}

TEST(ConnectionTent, PickWeightsFollowTheIntegrandAcrossBins) {
  // Measured (mean relative L2 of the shares) at 5 mm: the model 1.36 % (with the shifted tent's
  // shares instead of the bubble's, sampler revision 25: 1.15 %; the bubble is closer to the area
  // and gives less error in renders, docs/rendering.md), the exact area 3.04 %; the tent without
  // the fall 3.43 %, without the lowered peak 1.23 %, with neither and the overlap floor at 5 %
  // (sampler revision 17) 4.21 %.
  const auto [model, area] = tent_share_errors(0.005, 600);
  EXPECT_LT(model, 0.5 * area);
  EXPECT_LT(model, 0.02);
  const auto [fine_model, fine_area] = tent_share_errors(0.0005, 1500);
  EXPECT_LT(fine_model, 0.5 * fine_area);
  EXPECT_LT(fine_model, 0.025);  // measured 1.35 % (revision 25: 1.41 %), the exact area 3.10 %
}

// A bin's sample weights over `area` (the exact area in the bin): their mean, relative spread
// and largest value over n samples, and how many draws found no point.
struct WeightStats {
  double mean = 0, spread = 0, largest = 0;
  int failed = 0;
};
WeightStats bin_weights(EllipsoidalConnection& conn, int k, double area, std::uint64_t seed,
                        int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double sum = 0, sum2 = 0;
  WeightStats ws;
  for (int i = 0; i < n; ++i) {
    ConnectionSample smp;
    const bool ok = conn.sample(k, u(rng), u(rng), &smp);
    ws.failed += ok ? 0 : 1;
    const double w = ok ? smp.inv_pdf / area : 0.0;
    sum += w;
    sum2 += w * w;
    ws.largest = std::max(ws.largest, w);
  }
  ws.mean = sum / n;
  ws.spread = std::sqrt(sum2 / n - ws.mean * ws.mean);
  return ws;
}

// A one-triangle connection's triangle at importance 1, built, and its weights in bin k against
// `area` over kWeightSamples samples, printed under `what`.
constexpr int kWeightSamples = 200000;
WeightStats built_bin_weights(EllipsoidalConnection& conn, int k, double area, std::uint64_t seed,
                              const char* what) {
  conn.set_importance(0, 1.0, true);
  conn.build();
  const WeightStats ws = bin_weights(conn, k, area, seed, kWeightSamples);
  std::printf("%s: area estimate %.5f of the area, relative spread %.3f, largest weight %.2f\n",
              what, ws.mean, ws.spread, ws.largest);
  return ws;
}

// The measured-rate model where a triangle's minimum lies on an edge just short of a vertex (the
// case of a bunny render's worst bin at one sample): a triangle 2 cm across facing a confocal
// focus 0.573 m away, the foot of the focus' perpendicular 1 mm outside its first edge and 1.5 mm
// along it from the first vertex, so the path length's minimum is on that edge 3.9 um below the
// vertex's in a range of 742 um. The section's chord reaches the vertex within those microns and
// the rate is then nearly flat, so a square-root first piece over an even eighth of the range
// (93 um) puts far too little density near the start. One bin holds the whole range; the area
// estimates inv_pdf of the bin's samples are unbiased either way (the chi-square cases above),
// and here they must stay close to the area: the relative spread and the largest weight over
// 200,000 samples.
TEST(ConnectionRates, EdgeMinimumNearAVertexKeepsTheWeightsNearTheArea) {
  const double z = 0.573;
  const std::vector<Vec3> v{Vec3(-0.0015, 0.001, z), Vec3(0.0185, 0.001, z), Vec3(0.005, 0.02, z)};
  const PathLengthBvh bvh = PathLengthBvh::from_mesh(v, {{0, 1, 2}});
  ConnectionMesh mesh(bvh);
  mesh.strips = false;  // its whole range is in one bin: the strips would draw it by area
  EllipsoidalConnection conn(mesh);
  const Vec3 f(0, 0, 0);
  const double tau0 = 2.0 * z, dt = 0.002;  // the range is [2z + 1.7e-6, 2z + 7.4e-4]
  ASSERT_EQ(conn.query(f, f, tau0, dt, 0, 0), 1u);
  const WeightStats ws =
      built_bin_weights(conn, 0, bvh.triangle(0).area(), 5, "edge minimum near a vertex");
  EXPECT_EQ(ws.failed, 0);
  // Measured: mean 1.0001, spread 0.122, largest 1.42 with the first piece ending at the vertex;
  // spread 0.342, largest 5.76 with the even first piece (sampler revision 19). (The far
  // triangle's cases above, a minimum 1e-4 below the vertex in a 4 cm range: their area
  // estimates' standard error 4.1e-8 -> 7.6e-10.)
  EXPECT_NEAR(ws.mean, 1.0, 5.0 * ws.spread / std::sqrt(double(kWeightSamples)));
  EXPECT_LT(ws.spread, 0.2);
  EXPECT_LT(ws.largest, 3.0);
}

// A tent triangle whose lowest edge is nearly level in path length (its two ends 50 um apart in
// path length, its midpoint ~115 um below them: the case of a 64-sample bunny render's worst
// bins). Its range starts on that edge, below the lowest vertex value g0; the first bin holds a
// sliver of it (and takes the measured rates), the second the rest of the gap below g0 and most
// of the triangle, and there tau comes from the tent's mixture. Just below g0 the area density
// is near the tent's peak (the whole edge bulges below it), so a density uniform over the whole
// bin put samples there at up to 49x their bin's mean weight (relative spread 0.76, sampler
// revision 26); uniform over the gap alone the largest is 1.74x (spread 0.046). The weights' mean
// is the exact area in the bin.
TEST(ConnectionTent, ANearLevelLowestEdgeKeepsTheWeightsBelowG0Bounded) {
  const double z = 0.8675;
  const std::vector<Vec3> v{Vec3(-0.01, 0, z), Vec3(0.01, 0, z + 2.5e-5), Vec3(0, 0.02, z + 0.01)};
  const PathLengthBvh bvh = PathLengthBvh::from_mesh(v, {{0, 1, 2}});
  const ConnectionMesh mesh(bvh);
  EllipsoidalConnection conn(mesh);
  const Vec3 f(0, 0, 0);
  const PathLengthRange r = path_length_range(f, f, bvh.triangle(0));
  const double g0 = 2.0 * v[0].norm();
  ASSERT_GT(g0 - r.min, 5e-5);                        // a gap below the lowest vertex value
  const double dt = 0.004, tau0 = r.min - dt + 1e-5;  // bin 0 ends 10 um past the range's start
  ASSERT_EQ(conn.query(f, f, tau0, dt, 0, 1), 1u);
  const SectionSetup st = prepare_section(Foci(f, f), bvh.triangle(0));
  const double area =
      area_below(st, tau0 + 2.0 * dt - 2.0 * st.h) - area_below(st, tau0 + dt - 2.0 * st.h);
  const WeightStats ws = built_bin_weights(conn, 1, area, 9, "near-level lowest edge");
  EXPECT_NEAR(ws.mean, 1.0, 5.0 * ws.spread / std::sqrt(double(kWeightSamples)));
  EXPECT_LT(ws.largest, 5.0);
}

// A triangle 3 cm across, nearly facing a confocal focus 0.68 m away, whose top edge is nearly
// level in path length (its ends 20 um apart) and bulges 0.33 mm below them in the middle: the
// case of the 32x32 bench scene's worst bins at 4 samples. The section rate over the top bin
// peaks where the section leaves that edge, at its minimum, and with the measured-rate model's
// nodes evenly spaced the samples near there carried up to 1.50x the bin's mean weight (spread
// 0.080); with a node on each kink (rate_nodes) the largest is 1.04x (spread 0.100: the
// samples' low weights, where the model's uniform share oversamples, are not fireflies). The
// weights' mean is the exact area in the bin.
TEST(ConnectionRates, ANearLevelTopEdgeKeepsTheWeightsNearTheArea) {
  const double z = 0.68;
  const std::vector<Vec3> v{Vec3(0, 0.025, z - 0.0035), Vec3(-0.015, 0, z),
                            Vec3(0.015, 0, z + 1e-5)};
  const PathLengthBvh bvh = PathLengthBvh::from_mesh(v, {{0, 1, 2}});
  ConnectionMesh mesh(bvh);
  mesh.strips = false;  // such a triangle's gradient turns too much for the strips
  EllipsoidalConnection conn(mesh);
  const Vec3 f(0, 0, 0);
  const PathLengthRange r = path_length_range(f, f, bvh.triangle(0));
  const double dt = 0.005, tau0 = r.max - 0.003;  // bin 1 holds the range's top 3 mm
  ASSERT_EQ(conn.query(f, f, tau0 - dt, dt, 0, 1), 1u);
  const SectionSetup st = prepare_section(Foci(f, f), bvh.triangle(0));
  const double area = area_below(st, r.max + 1e-9) - area_below(st, tau0);
  const WeightStats ws = built_bin_weights(conn, 1, area, 13, "near-level top edge");
  EXPECT_EQ(ws.failed, 0);
  EXPECT_NEAR(ws.mean, 1.0, 5.0 * ws.spread / std::sqrt(double(kWeightSamples)));
  EXPECT_LT(ws.largest, 1.25);
}

// A bunny triangle from the 32x32 bench scene (scan point 352, bin 122: one of its worst bins at
// 4 samples), 1.9 cm across, 0.61 m from its confocal spot: its lowest vertex is its minimum, and
// the piece below its middle vertex rises 0.51 mm of path length under an edge that dips 0.10 mm
// below the tent's line between them (a fifth of the rise), while against its whole width (6.6
// mm) the largest deficit (0.15 mm) leaves it on the tent (kRateBeta). Its first bin holds that
// piece and the range's lowest millimetre. On the tent the samples there had a relative spread of
// 0.097 and carried up to 1.56x the bin's mean weight; with the piece's bin on the measured rates
// (kNearLevelDeficit) the spread is 0.018 and the largest 1.12x. The weights' mean is the exact
// area in the bin.
TEST(ConnectionRates, ANearLevelLowPieceKeepsTheWeightsNearTheArea) {
  const std::vector<Vec3> v{Vec3(-0.112413942, -0.230263409, 0.554209784),
                            Vec3(-0.100967692, -0.227066189, 0.548351616),
                            Vec3(-0.096751175, -0.241085441, 0.554676324)};
  const PathLengthBvh bvh = PathLengthBvh::from_mesh(v, {{0, 1, 2}});
  const ConnectionMesh mesh(bvh);
  EllipsoidalConnection conn(mesh);
  const Vec3 f(-0.140625, -0.484375, 0.0);
  const double tau0 = 1.21, dt = 0.005;  // the scene's bin 122
  ASSERT_EQ(conn.query(f, f, tau0, dt, 0, 0), 1u);
  const SectionSetup st = prepare_section(Foci(f, f), bvh.triangle(0));
  const double area = area_below(st, tau0 + dt - 2.0 * st.h);
  const WeightStats ws = built_bin_weights(conn, 0, area, 17, "near-level low piece");
  EXPECT_EQ(ws.failed, 0);
  EXPECT_NEAR(ws.mean, 1.0, 5.0 * ws.spread / std::sqrt(double(kWeightSamples)));
  EXPECT_LT(ws.spread, 0.05);
  EXPECT_LT(ws.largest, 1.3);
}

}  // namespace
}  // namespace ellipsis
