// The path tracer against the contract's analytic check value, plus determinism and time budgets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ellipsis/render/renderer.h"

namespace ellipsis {
namespace {

RenderConfig parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  auto doc = ConfigDocument::load_string(text, "test.yaml");
  for (const auto& o : overrides) doc->apply_override(o);
  return parse_render_config(ConfigNode::root(doc));
}

// docs/conventions.md check value: infinite plane at depth z, confocal, bin [L0, L1] with r = L/2 >= z:
// (rho_w/pi)^2 (rho/pi) (pi z^4 / 3) (r0^-6 - r1^-6).
double plane_bin(double rho_w, double rho, double z, double l0, double l1) {
  const double r0 = l0 / 2, r1 = l1 / 2;
  const double k = (rho_w / std::numbers::pi) * (rho_w / std::numbers::pi) * (rho / std::numbers::pi);
  return k * std::numbers::pi * std::pow(z, 4) / 3.0 * (std::pow(r0, -6) - std::pow(r1, -6));
}

// The plane is a 40 m square at z = 0.5 (shells up to r = 1.5 m stay on it from every scan
// point). Each of the 16x16 scan points is an independent replica of the same expectation, so
// the spread across points gives each bin's standard error. Bound: |z-score| < 4.5 per bin (for
// 20 Gaussian bins a false failure has probability ~1e-4), and the relative L2 error over bins
// within 3x its own expected statistical size.
TEST(Pathtrace, InfinitePlaneCheckValue) {
  const double z = 0.5, rho = 0.8, rho_w = 0.9;
  const RenderConfig c = parse(
      "scene: {objects: [{shape: quad, size: [40, 40], position: [0, 0, 0.5], albedo: 0.8}]}\n"
      "wall: {size: [2, 2], albedo: 0.9}\n"
      "capture: {grid: [16, 16], extent: [0.2, 0.2]}\n"
      "time: {bins: 20, bin_width: 0.1, start: 1.0}\n"
      "render: {method: pathtrace, samples: 20000, seed: 3}\n"
      "ground_truth: {enabled: false}\n");
  const RenderResult r = render(c, {});
  const Capture& cap = r.capture;
  const int n = cap.nx * cap.ny;
  double err2 = 0, ref2 = 0, var_sum = 0;
  for (int k = 0; k < cap.bins; ++k) {
    double mean = 0, sq = 0;
    for (int p = 0; p < n; ++p) {
      const double v = cap.H[std::size_t(p) * cap.bins + k];
      mean += v;
      sq += v * v;
    }
    mean /= n;
    const double var = (sq / n - mean * mean) * n / (n - 1);
    const double se = std::sqrt(var / n);
    const double l0 = 1.0 + k * 0.1, ref = plane_bin(rho_w, rho, z, l0, l0 + 0.1);
    ASSERT_GT(se, 0);
    EXPECT_LT(std::abs(mean - ref) / se, 4.5) << "bin " << k << " mean " << mean << " ref " << ref;
    err2 += (mean - ref) * (mean - ref);
    ref2 += ref * ref;
    var_sum += se * se;
  }
  const double rel_l2 = std::sqrt(err2 / ref2), expected = std::sqrt(var_sum / ref2);
  EXPECT_LT(rel_l2, 3 * expected);
  EXPECT_LT(rel_l2, 0.01);
  RecordProperty("relative_l2_error", std::to_string(rel_l2));
  std::printf("plane check: relative L2 error %.4g (statistical expectation %.4g)\n", rel_l2, expected);
}

TEST(Pathtrace, DeviceLegsShiftTheTransient) {
  const std::string scene =
      "scene: {objects: [{shape: quad, size: [40, 40], position: [0, 0, 0.5]}]}\n"
      "capture: {grid: [1, 1], extent: [0.01, 0.01], laser_position: [0, 0, 0.3],"
      " sensor_position: [0, 0, 0.4]}\n"
      "time: {bins: 100, bin_width: 0.02, start: 0.0}\n"
      "render: {method: pathtrace, samples: 4000, seed: 1}\nground_truth: {enabled: false}\n";
  const RenderResult a = render(parse(scene), {});
  const RenderResult b = render(parse(scene, {"time.include_device_legs=true"}), {});
  // Legs add 0.3 + 0.4 = 0.7 m = 35 bins exactly (scan point at the origin); same seed, same paths.
  for (int k = 0; k + 35 < 100; ++k) EXPECT_EQ(a.capture.H[k], b.capture.H[k + 35]) << k;
  EXPECT_TRUE(b.capture.t_accounts_first_and_last_bounces);
  // The first signal arrives at 2z = 1.0 m (bin 50) without legs.
  for (int k = 0; k < 50; ++k) EXPECT_EQ(a.capture.H[k], 0.0f);
  EXPECT_GT(a.capture.H[50], 0.0f);
}

TEST(Render, DeterministicAcrossThreadCounts) {
  const RenderConfig c = parse(
      "scene: {objects: [{shape: sphere, size: 0.15, position: [0.05, 0, 0.5], tessellation: 2},"
      "{shape: box, size: [0.3, 0.2, 0.1], position: [-0.1, 0.1, 0.8], rotation: [10, 20, 30]}]}\n"
      "capture: {grid: [8, 8]}\ntime: {bins: 128, bin_width: 0.02, start: 0.5}\n"
      "render: {method: pathtrace, samples: 500, seed: 11}\nground_truth: {resolution: [16, 16]}\n");
  const RenderResult one = render(c, {1, false});
  const RenderResult two = render(c, {2, false});
  ASSERT_EQ(one.capture.H.size(), two.capture.H.size());
  EXPECT_TRUE(one.capture.H == two.capture.H);
  EXPECT_TRUE(one.ground_truth.depth == two.ground_truth.depth);
  double total = 0;
  for (float v : one.capture.H) total += v;
  EXPECT_GT(total, 0.0);
  // A different seed gives a different (but statistically equal) result.
  RenderConfig c2 = c;
  c2.render.seed = 12;
  EXPECT_FALSE(render(c2, {2, false}).capture.H == one.capture.H);
}

TEST(Render, TimeBudgetRunsFittedPasses) {
  RenderConfig c = parse(
      "scene: {objects: [{shape: quad, size: [0.5, 0.5], position: [0, 0, 0.5]}]}\n"
      "capture: {grid: [4, 4]}\ntime: {bins: 64, bin_width: 0.05}\n"
      "render: {method: pathtrace, samples: 100, time_budget: 0.2}\nground_truth: {enabled: false}\n");
  const RenderResult r = render(c, {});
  // Passes fitted to the budget (render/pass_schedule.h): render.samples does not limit them,
  // and a 1-sample pass of 16 pairs takes microseconds.
  ASSERT_FALSE(r.stats.pass_samples.empty());
  EXPECT_GT(r.stats.samples_per_point, 100);
  long long sum = 0;
  for (long long s : r.stats.pass_samples) sum += s;
  EXPECT_LE(r.stats.samples_per_point, sum);
  EXPECT_LE(r.stats.seconds_render, 0.2 * 1.1 + 0.05);
}

TEST(GroundTruth, DepthAndNormalOfATiltedQuad) {
  // A quad tilted 30 degrees about x: depth z(y) = 0.6 + y tan(30 deg) over its footprint.
  const RenderConfig c = parse(
      "scene: {objects: [{shape: quad, size: [0.4, 0.4], position: [0, 0, 0.6], rotation: [30, 0, 0]}]}\n"
      "capture: {grid: [2, 2]}\ntime: {bins: 8}\nrender: {method: pathtrace, samples: 1}\n"
      "ground_truth: {resolution: [32, 32], extent: [1.0, 1.0]}\n");
  const GroundTruth gt = render(c, {}).ground_truth;
  ASSERT_EQ(gt.nx, 32);
  const double t = std::tan(30.0 * std::numbers::pi / 180.0);
  int hits = 0;
  for (int ix = 0; ix < gt.nx; ++ix)
    for (int iy = 0; iy < gt.ny; ++iy) {
      const std::size_t i = std::size_t(ix) * gt.ny + iy;
      const double x = gt.x(ix), y = gt.y(iy);
      const bool inside = std::abs(x) < 0.2 && std::abs(y) < 0.2 * std::cos(30.0 * std::numbers::pi / 180.0);
      if (gt.depth[i] < 0) {
        EXPECT_FALSE(inside) << x << " " << y;
        continue;
      }
      ++hits;
      EXPECT_NEAR(gt.depth[i], 0.6 + y * t, 1e-5);
      EXPECT_NEAR(gt.normal[i * 3 + 1], std::sin(30.0 * std::numbers::pi / 180.0), 1e-6);
      EXPECT_NEAR(gt.normal[i * 3 + 2], -std::cos(30.0 * std::numbers::pi / 180.0), 1e-6);
    }
  EXPECT_GT(hits, 100);
}

}  // namespace
}  // namespace ellipsis
