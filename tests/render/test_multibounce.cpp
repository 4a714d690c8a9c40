// Paths beyond three bounces (render.max_bounces, render.bounces): the order-4 signal of two
// facing patches against an independent double-area quadrature per bin, the order-n throughput
// against the order-3 one, per-order sums, exact-order filtering, the convex-scene rule, and
// determinism across thread counts.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ellipsis/core/rng.h"
#include "ellipsis/render/renderer.h"
#include "ellipsis/render/throughput.h"

namespace ellipsis {
namespace {

RenderConfig parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  auto doc = ConfigDocument::load_string(text, "test.yaml");
  for (const auto& o : overrides) doc->apply_override(o);
  return parse_render_config(ConfigNode::root(doc));
}

// ---- the order-n throughput -------------------------------------------------------------

TEST(OrderThroughput, OrderThreeIsTheThreeBounceFormula) {
  Pcg32 rng(7, 1);
  auto u = [&] { return rng.next_double(); };
  for (int i = 0; i < 1000; ++i) {
    const WallSpot l{Vec3(u() - 0.5, u() - 0.5, 0), Vec3::UnitZ()};
    const WallSpot s{Vec3(u() - 0.5, u() - 0.5, 0), Vec3::UnitZ()};
    const HiddenPoint x{Vec3(u() - 0.5, u() - 0.5, 0.2 + u()),
                        Vec3(u() - 0.5, u() - 0.5, u() - 0.5).normalized(), 0.3 + 0.6 * u()};
    const PathVertex path[3] = {wall_vertex(l, 0.7), hidden_vertex(x), wall_vertex(s, 0.7)};
    const double a = three_bounce_throughput(l, x, s, 0.7), b = path_throughput(path, 3);
    if (a == 0.0)
      EXPECT_EQ(b, 0.0) << i;
    else
      EXPECT_NEAR(b / a, 1.0, 1e-12) << i;
  }
}

TEST(OrderThroughput, SegmentFactorAndOpaqueRule) {
  // Two hidden points facing each other at distance 2 with cosines 1 and 0.6: 0.6 / 4.
  const PathVertex a{Vec3(0, 0, 1), Vec3::UnitX(), 0.5, false};
  const PathVertex b{Vec3(2, 0, 1), Vec3(-0.6, 0.8, 0), 0.5, false};
  EXPECT_NEAR(segment_geometry(a, b), 0.6 / 4.0, 1e-15);
  // |cos| at hidden vertices: flipping a normal changes nothing.
  PathVertex a_flipped = a;
  a_flipped.n = -a.n;
  EXPECT_NEAR(segment_geometry(a_flipped, b), 0.6 / 4.0, 1e-15);
  // The wall clamps: a wall vertex facing away from b gives 0.
  const PathVertex w{Vec3(0, 0, 0), Vec3::UnitZ(), 1.0, true};
  const PathVertex below{Vec3(0, 0, -1), Vec3::UnitZ(), 0.5, false};
  EXPECT_EQ(segment_geometry(w, below), 0.0);
  // Order 4 with the two neighbours of a hidden vertex on opposite sides: 0 (opaque).
  const PathVertex l{Vec3(0.3, 0, 0), Vec3::UnitZ(), 1.0, true};
  const PathVertex x1{Vec3(0, 0, 1), Vec3::UnitX(), 0.5, false};
  const PathVertex x2{Vec3(-1, 0, 1.5), Vec3::UnitZ(), 0.5, false};  // behind x1's plane
  const PathVertex x2_front{Vec3(1, 0, 1.5), Vec3::UnitZ(), 0.5, false};
  const PathVertex s{Vec3(0.5, 0, 0), Vec3::UnitZ(), 1.0, true};
  const PathVertex bad[4] = {l, x1, x2, s}, good[4] = {l, x1, x2_front, s};
  EXPECT_EQ(path_throughput(bad, 4), 0.0);
  EXPECT_GT(path_throughput(good, 4), 0.0);
}

// ---- two facing patches ------------------------------------------------------------------

// Patch A at (-0.2, 0, 0.4) tilted -45 degrees about y, B at (0.2, 0, 0.4) tilted +45: both face
// the wall and each other. 10 cm sides against 0.4-0.45 m distances.
constexpr double kSide = 0.1, kRhoA = 0.8, kRhoB = 0.6, kRhoW = 0.9;
const char* kPatches =
    "scene: {objects: [{shape: quad, size: [0.1, 0.1], position: [-0.2, 0, 0.4], rotation: [0, "
    "-45, 0],"
    " albedo: 0.8}, {shape: quad, size: [0.1, 0.1], position: [0.2, 0, 0.4], rotation: [0, 45, 0],"
    " albedo: 0.6}]}\n"
    "wall: {size: [2, 2], albedo: 0.9}\n"
    "capture: {grid: [8, 8], extent: [0.04, 0.04]}\n"
    "time: {bins: 45, bin_width: 0.02, start: 0.7}\n"
    "render: {method: pathtrace, samples: 150000, seed: 11, max_bounces: 4}\n"
    "ground_truth: {enabled: false}\n";

struct Patch {
  Vec3 centre, u, v, n;  // u, v: unit edge directions; n: normal
  double rho;
};

Patch make_patch(double cx, double angle_deg, double rho) {
  const double a = angle_deg * std::numbers::pi / 180.0;
  // R = Ry(a): x -> (cos a, 0, -sin a), z -> (sin a, 0, cos a).
  return {Vec3(cx, 0, 0.4), Vec3(std::cos(a), 0, -std::sin(a)), Vec3::UnitY(),
          Vec3(std::sin(a), 0, std::cos(a)), rho};
}

// Midpoints of an n x n grid of cells on the patch (each of area (kSide / n)^2).
std::vector<Vec3> patch_points(const Patch& p, int n) {
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      pts.push_back(p.centre + ((i + 0.5) / n - 0.5) * kSide * p.u +
                    ((j + 0.5) / n - 0.5) * kSide * p.v);
  return pts;
}

// The contract's order-n integrand written out again here, independently of throughput.h:
// (rho_w/pi)^2 prod (rho/pi) prod |cos||cos|/d^2 (wall cosines clamped), opaque rule at x's.
double cos_abs(const Vec3& n, const Vec3& d) {
  return std::abs(n.dot(d)) / d.norm();
}
bool same_side_of(const Vec3& n, const Vec3& x, const Vec3& a, const Vec3& b) {
  return n.dot(a - x) * n.dot(b - x) > 0;
}

constexpr int kFineOrder3 = 25;

// Reference bin integrals of pair (l = s) for orders 3 and 4: cells of the quadrature grid are
// binned by their path length (midpoint rule per bin).
void reference(const Vec3& l, const std::vector<Patch>& patches, int n, double t0, double dt,
               int bins, std::vector<double>& order3, std::vector<double>& order4) {
  const double pi = std::numbers::pi, fw = kRhoW / pi, cell = (kSide / n) * (kSide / n);
  const Vec3 nw = Vec3::UnitZ();
  auto bin = [&](double len) {
    const double k = std::floor((len - t0) / dt);
    return k >= 0 && k < bins ? int(k) : -1;
  };
  order3.assign(bins, 0.0);
  order4.assign(bins, 0.0);
  std::vector<std::vector<Vec3>> pts;
  for (const Patch& p : patches) pts.push_back(patch_points(p, n));
  // Order 3, a single-area integral, on a grid kFineOrder3 times finer: its midpoint binning
  // error stays below the ellipsoidal estimator's small standard error.
  const int n3 = kFineOrder3 * n;
  const double cell3 = (kSide / n3) * (kSide / n3);
  for (std::size_t i = 0; i < patches.size(); ++i)
    for (const Vec3& a : patch_points(patches[i], n3)) {
      const Vec3 la = a - l;
      const double g_la =
          std::max(0.0, nw.dot(la) / la.norm()) * cos_abs(patches[i].n, la) / la.squaredNorm();
      const int k3 = bin(2 * la.norm());
      if (k3 >= 0) order3[k3] += fw * fw * (patches[i].rho / pi) * g_la * g_la * cell3;
    }
  for (std::size_t i = 0; i < patches.size(); ++i)
    for (const Vec3& a : pts[i]) {
      const Vec3 la = a - l;
      const double g_la =
          std::max(0.0, nw.dot(la) / la.norm()) * cos_abs(patches[i].n, la) / la.squaredNorm();
      for (std::size_t j = 0; j < patches.size(); ++j) {
        if (j == i) continue;
        for (const Vec3& b : pts[j]) {
          if (!same_side_of(patches[i].n, a, l, b) || !same_side_of(patches[j].n, b, a, l))
            continue;
          const Vec3 ab = b - a, bl = l - b;
          const double g_ab =
              cos_abs(patches[i].n, ab) * cos_abs(patches[j].n, ab) / ab.squaredNorm();
          const double g_bl =
              std::max(0.0, nw.dot(-bl) / bl.norm()) * cos_abs(patches[j].n, bl) / bl.squaredNorm();
          const int k4 = bin(la.norm() + ab.norm() + bl.norm());
          if (k4 >= 0)
            order4[k4] += fw * fw * (patches[i].rho / pi) * (patches[j].rho / pi) * g_la * g_ab *
                          g_bl * cell * cell;
        }
      }
    }
}

// Per bin, sum over the 64 scan points of (rendered - reference); its standard error from the
// spread of the per-point differences (nearby points: nearly equal variances). |z| < 4.5 per bin
// (about 1e-4 false failures over the bins) for the bins holding at least kTestedShare of the
// reference (the rim bins, reached by a handful of samples, have no usable spread; they are in
// the total), and the total within 4.5 standard errors and 8 %.
constexpr double kTestedShare = 0.01;

void expect_matches(const std::vector<std::vector<double>>& mc,
                    const std::vector<std::vector<double>>& ref, const char* what) {
  const std::size_t points = mc.size(), bins = mc[0].size();
  double total_ref = 0;
  for (const auto& row : ref)
    for (double v : row) total_ref += v;
  double sum_mc = 0, sum_ref = 0, var_total = 0;
  int bins_with_signal = 0;
  for (std::size_t k = 0; k < bins; ++k) {
    double d = 0, d2 = 0, r = 0;
    for (std::size_t p = 0; p < points; ++p) {
      const double e = mc[p][k] - ref[p][k];
      d += e;
      d2 += e * e;
      r += ref[p][k];
    }
    const double var = (d2 - d * d / points) / (points - 1);
    const double se = std::sqrt(var * points);
    sum_mc += d + r;
    sum_ref += r;
    var_total += var * points;
    if (!(r >= kTestedShare * total_ref)) continue;
    ++bins_with_signal;
    ASSERT_GT(se, 0.0) << what << " bin " << k;
    EXPECT_LT(std::abs(d) / se, 4.5)
        << what << " bin " << k << ": rendered " << (d + r) << " reference " << r;
  }
  EXPECT_GE(bins_with_signal, 3) << what;
  EXPECT_LT(std::abs(sum_mc - sum_ref), 4.5 * std::sqrt(var_total)) << what;
  EXPECT_LT(std::abs(sum_mc / sum_ref - 1.0), 0.08) << what;
  std::printf("%s: total %.6g, reference %.6g (ratio %.4f, standard error %.2g)\n", what, sum_mc,
              sum_ref, sum_mc / sum_ref, std::sqrt(var_total) / sum_ref);
}

// Orders 3 and 4 of the render with `overrides` against the quadrature, and its order-3 part
// against the max_bounces 3 render, number for number (same streams).
void check_two_patches(const std::vector<std::string>& overrides) {
  const RenderConfig c = parse(kPatches, overrides);
  ASSERT_EQ(c.render.min_order, 3);
  ASSERT_EQ(c.render.max_order, 4);
  const RenderResult r = render(c, {});
  ASSERT_EQ(r.order_H.size(), 2u);
  const Capture& cap = r.capture;
  const std::vector<Patch> patches = {make_patch(-0.2, -45, kRhoA), make_patch(0.2, 45, kRhoB)};
  std::vector<std::vector<double>> mc3, mc4, ref3, ref4;
  for (std::size_t p = 0; p < cap.pairs(); ++p) {
    std::vector<double> a, b;
    reference(cap.grid_xyz[p], patches, 20, cap.t_start, cap.delta_t, cap.bins, a, b);
    ref3.push_back(a);
    ref4.push_back(b);
    mc3.emplace_back(r.order_H[0].begin() + p * cap.bins,
                     r.order_H[0].begin() + (p + 1) * cap.bins);
    mc4.emplace_back(r.order_H[1].begin() + p * cap.bins,
                     r.order_H[1].begin() + (p + 1) * cap.bins);
  }
  expect_matches(mc3, ref3, "order 3");
  expect_matches(mc4, ref4, "order 4");

  std::vector<std::string> three = overrides;
  three.push_back("render.max_bounces=3");
  const RenderResult r3 = render(parse(kPatches, three), {});
  ASSERT_TRUE(r3.order_H.empty());
  for (std::size_t i = 0; i < r3.capture.H.size(); ++i)
    ASSERT_EQ(r.order_H[0][i], r3.capture.H[i]) << i;
}

TEST(Multibounce, TwoFacingPatchesOrderFourAgainstDoubleAreaQuadrature) {
  check_two_patches({});
}

// The ellipsoidal estimator's prefix/suffix connections with their balance-heuristic weights
// (render/ellipsoidal_paths.h): the same quadrature, per bin.
TEST(Multibounce, TwoFacingPatchesEllipsoidalOrderFour) {
  check_two_patches({"render.method=ellipsoidal", "render.samples=1500"});
}

// ---- corner: per-order sums, filters, threads ---------------------------------------------

// Two perpendicular quads: a back quad parallel to the wall and a side quad along x = 0.25.
const char* kCorner =
    "scene: {objects: [{shape: quad, size: [0.5, 0.5], position: [0, 0, 0.6]},"
    " {shape: quad, size: [0.5, 0.5], position: [0.25, 0, 0.35], rotation: [0, 90, 0]}]}\n"
    "capture: {grid: [4, 4], extent: [0.3, 0.3]}\n"
    "time: {bins: 64, bin_width: 0.05, start: 0.5}\n"
    "render: {method: pathtrace, samples: 4000, seed: 5, max_bounces: 5}\n"
    "ground_truth: {enabled: false}\n";

TEST(Multibounce, PerOrderCapturesSumToTheTotal) {
  const RenderResult r = render(parse(kCorner), {});
  ASSERT_EQ(r.first_order, 3);
  ASSERT_EQ(r.order_H.size(), 3u);
  ASSERT_EQ(r.stats.order_energy.size(), 3u);
  ASSERT_TRUE(r.stats.no_interreflection.empty());
  for (std::size_t i = 0; i < r.capture.H.size(); ++i) {
    const double sum = double(r.order_H[0][i]) + r.order_H[1][i] + r.order_H[2][i];
    ASSERT_NEAR(r.capture.H[i], sum, 1e-6 * sum + 1e-30) << i;
  }
  // Each order carries signal, decreasing with the order; order 4 arrives later than order 3.
  EXPECT_GT(r.stats.order_energy[1], 0.0);
  EXPECT_GT(r.stats.order_energy[2], 0.0);
  EXPECT_GT(r.stats.order_energy[0], r.stats.order_energy[1]);
  EXPECT_GT(r.stats.order_energy[1], r.stats.order_energy[2]);
  // The per-order capture: same header, scene_info tagged with its order.
  const Capture c4 = order_capture(r, 1);
  EXPECT_EQ(c4.H, r.order_H[1]);
  EXPECT_NE(c4.scene_info.find("order: 4"), std::string::npos);
  EXPECT_NE(r.capture.scene_info.find("order_energy"), std::string::npos);
  EXPECT_EQ(order_capture_path("out/a.h5", 4), std::filesystem::path("out/a.order4.h5"));
}

TEST(Multibounce, OrderFilterGivesTheFullRendersOrders) {
  const RenderResult full = render(parse(kCorner), {});
  // Exactly the same numbers: the walk beyond order 3 draws from its own stream, and orders
  // outside the filter are traced through, only not recorded.
  const RenderResult only4 = render(parse(kCorner, {"render.bounces=[4, 4]"}), {});
  ASSERT_TRUE(only4.order_H.empty());
  EXPECT_EQ(only4.capture.H, full.order_H[1]);
  const RenderResult four_five = render(parse(kCorner, {"render.bounces=[4, 5]"}), {});
  ASSERT_EQ(four_five.order_H.size(), 2u);
  EXPECT_EQ(four_five.order_H[0], full.order_H[1]);
  EXPECT_EQ(four_five.order_H[1], full.order_H[2]);
  const RenderResult upto4 = render(parse(kCorner, {"render.max_bounces=4"}), {});
  EXPECT_EQ(upto4.order_H[0], full.order_H[0]);
  EXPECT_EQ(upto4.order_H[1], full.order_H[1]);
}

TEST(Multibounce, DeterministicAcrossThreadCounts) {
  const RenderConfig c = parse(kCorner);
  const RenderResult one = render(c, {1, false}), two = render(c, {2, false});
  EXPECT_EQ(one.capture.H, two.capture.H);
  EXPECT_EQ(one.order_H, two.order_H);
}

TEST(Multibounce, WallInterreflectionAddsOrdersThroughTheWall) {
  // A single plane cannot interreflect by itself: with wall.interreflect the path
  // l -> x -> wall -> x' -> s (order 5) carries light, and order 4 (l -> x -> wall -> s) stays 0
  // (the last wall segment lies in the wall plane).
  const std::string plane =
      "scene: {objects: [{shape: quad, size: [1.0, 1.0], position: [0, 0, 0.3]}]}\n"
      "capture: {grid: [2, 2], extent: [0.2, 0.2]}\n"
      "time: {bins: 64, bin_width: 0.05, start: 0.4}\n"
      "render: {method: pathtrace, samples: 3000, seed: 2, max_bounces: 5}\n"
      "ground_truth: {enabled: false}\n";
  const RenderResult closed = render(parse(plane), {});
  EXPECT_EQ(closed.stats.no_interreflection, "a single plane");
  const RenderResult open = render(parse(plane, {"wall.interreflect=true"}), {});
  EXPECT_TRUE(open.stats.no_interreflection.empty());
  EXPECT_EQ(open.stats.order_energy[1], 0.0);
  EXPECT_GT(open.stats.order_energy[2], 0.0);
  // Order 5 through the wall arrives no earlier than twice the round trip (4 z = 1.2 m).
  for (std::size_t p = 0; p < open.capture.pairs(); ++p)
    for (int k = 0; k < open.capture.bins; ++k)
      if (0.4 + (k + 1) * 0.05 < 1.2 - 1e-9) {
        EXPECT_EQ(open.order_H[2][p * 64 + k], 0.0f) << k;
      }
  // Order 3 is the same either way.
  EXPECT_EQ(open.order_H[0], closed.order_H[0]);
}

TEST(Multibounce, ConvexSceneHasExactZerosAboveOrderThree) {
  const std::string sphere =
      "scene: {objects: [{shape: sphere, size: [0.2], position: [0, 0, 0.5], tessellation: 2}]}\n"
      "capture: {grid: [3, 3], extent: [0.3, 0.3]}\n"
      "time: {bins: 48, bin_width: 0.04, start: 0.4}\n"
      "render: {method: pathtrace, samples: 2000, seed: 9, max_bounces: 5}\n"
      "ground_truth: {enabled: false}\n";
  const RenderResult r = render(parse(sphere), {});
  EXPECT_EQ(r.stats.no_interreflection, "one convex object");
  ASSERT_EQ(r.order_H.size(), 3u);
  for (std::size_t o = 1; o < 3; ++o)
    for (float v : r.order_H[o]) ASSERT_EQ(v, 0.0f);
  EXPECT_NE(r.capture.scene_info.find("no interreflection in one convex object"),
            std::string::npos);
  // Order 3 is unchanged from the max_bounces 3 render.
  const RenderResult r3 = render(parse(sphere, {"render.max_bounces=3"}), {});
  EXPECT_EQ(r.order_H[0], r3.capture.H);
  EXPECT_EQ(r.capture.H, r3.capture.H);
}

// ---- config -------------------------------------------------------------------------------

TEST(Multibounce, OrderKeysParseWithDefaultsAndLocatedErrors) {
  const std::string base = "render: {method: pathtrace}\n";
  RenderConfig c = parse(base);
  EXPECT_EQ(c.render.min_order, 3);
  EXPECT_EQ(c.render.max_order, 3);
  EXPECT_FALSE(c.wall.interreflect);
  EXPECT_FALSE(c.output.per_order);
  c = parse(base, {"render.bounces=[4, 6]"});
  EXPECT_EQ(c.render.min_order, 4);
  EXPECT_EQ(c.render.max_order, 6);
  c = parse(base, {"render.max_bounces=5"});
  EXPECT_EQ(c.render.min_order, 3);
  EXPECT_EQ(c.render.max_order, 5);
  // The resolved config round-trips.
  c = parse(base, {"render.bounces=[4, 5]", "wall.interreflect=true", "output.per_order=true"});
  const RenderConfig back = parse(to_yaml(c));
  EXPECT_EQ(back.render.min_order, 4);
  EXPECT_EQ(back.render.max_order, 5);
  EXPECT_TRUE(back.wall.interreflect);
  EXPECT_TRUE(back.output.per_order);

  auto error_of = [&](const std::vector<std::string>& overrides) {
    try {
      parse(base, overrides);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of({"render.bounces=[5, 4]"}).find("min exceeds max"), std::string::npos);
  EXPECT_NE(error_of({"render.max_bounces=4", "render.bounces=[3, 5]"}).find("exceed max_bounces"),
            std::string::npos);
  EXPECT_NE(error_of({"render.max_bounces=2"}).find("out of range [3, 16]"), std::string::npos);
  // Both estimators render any order.
  EXPECT_EQ(error_of({"render.max_bounces=4", "render.method=ellipsoidal"}), "");
  EXPECT_NE(error_of({"render.max_bounces=4", "render.visibility=false"}).find("visibility"),
            std::string::npos);
  EXPECT_NE(error_of({"output.per_order=true"}).find("more than one rendered order"),
            std::string::npos);
}

}  // namespace
}  // namespace ellipsis
