// Orders above 3 of the ellipsoidal estimator (render/ellipsoidal_paths.h) against path tracing,
// independent estimators of the same bin integrals, on the bench scenes bench/corner.yaml and
// bench/box_room.yaml and on a plane that interreflects only through the wall (where the
// connection strategy at the wall vertex cannot produce the path and must get no weight); and
// its exact identities: per-order outputs summing to the total, exact-order filters giving the
// full render's numbers, thread-count determinism, exact zeros where nothing interreflects.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "ellipsis/render/renderer.h"

namespace ellipsis {
namespace {

RenderConfig parse(const std::string& text, const std::vector<std::string>& overrides) {
  auto doc = ConfigDocument::load_string(text, "test.yaml");
  for (const auto& o : overrides) doc->apply_override(o);
  return parse_render_config(ConfigNode::root(doc));
}

// A bench scene as a render config: the file without its `bench:` section (the last one).
RenderConfig bench_scene(const std::string& name, const std::vector<std::string>& overrides) {
  std::ifstream in(std::string(ELLIPSIS_SOURCE_DIR) + "/bench/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::size_t cut = text.find("\nbench:");
  if (cut != std::string::npos) text.resize(cut + 1);
  EXPECT_FALSE(text.empty()) << name;
  return parse(text, overrides);
}

// Per order, the signal summed over scan points in groups of kGroup bins, for one render.
constexpr int kGroup = 4;
std::vector<std::vector<double>> grouped(const RenderResult& r) {
  std::vector<std::vector<double>> out;
  const int bins = r.capture.bins, groups = (bins + kGroup - 1) / kGroup;
  for (const auto& h : r.order_H) {
    std::vector<double> g(std::size_t(groups), 0.0);
    for (std::size_t i = 0; i < h.size(); ++i) g[(i % std::size_t(bins)) / kGroup] += h[i];
    out.push_back(g);
  }
  return out;
}

struct Moments {
  std::vector<std::vector<double>> mean, var_of_mean;  // per order, per group (last: total)
};

// Mean and variance of the mean over `seeds` independent renders.
Moments over_seeds(const std::function<RenderConfig(int)>& config, int seeds) {
  std::vector<std::vector<std::vector<double>>> runs;
  for (int i = 0; i < seeds; ++i) {
    auto g = grouped(render(config(i), {}));
    for (auto& order : g) {
      double total = 0;
      for (double v : order) total += v;
      order.push_back(total);
    }
    runs.push_back(g);
  }
  Moments m;
  m.mean = runs[0];
  m.var_of_mean = runs[0];
  for (std::size_t o = 0; o < runs[0].size(); ++o)
    for (std::size_t k = 0; k < runs[0][o].size(); ++k) {
      double s = 0, s2 = 0;
      for (const auto& r : runs) {
        s += r[o][k];
        s2 += r[o][k] * r[o][k];
      }
      const double mean = s / seeds;
      m.mean[o][k] = mean;
      m.var_of_mean[o][k] = std::max(0.0, (s2 - seeds * mean * mean) / (seeds - 1)) / seeds;
    }
  return m;
}

// Per order (from order 4 on), every bin group holding >= kTestedShare of the order's signal and
// the total agree within 4.5 combined standard errors (16 seeds each: ~30 degrees of freedom, a
// false failure per comparison below 1e-4); the totals also within 5 %.
constexpr int kSeeds = 16;
constexpr double kTestedShare = 0.02;

void expect_agree(const std::string& scene_yaml, const std::vector<std::string>& overrides,
                  long long ellipsoidal_samples, long long pathtrace_samples, bool from_file) {
  auto make = [&](const char* method, long long samples) {
    return [&, method, samples](int seed) {
      std::vector<std::string> o = overrides;
      o.push_back(std::string("render.method=") + method);
      o.push_back("render.samples=" + std::to_string(samples));
      o.push_back("render.seed=" + std::to_string(1000 + seed));
      return from_file ? bench_scene(scene_yaml, o) : parse(scene_yaml, o);
    };
  };
  const Moments e = over_seeds(make("ellipsoidal", ellipsoidal_samples), kSeeds);
  const Moments p = over_seeds(make("pathtrace", pathtrace_samples), kSeeds);
  ASSERT_EQ(e.mean.size(), p.mean.size());
  // Index 0 is order 3 on the bench scenes (its own tests: test_ellipsoidal.cpp) and order 4 on
  // the plane (exactly 0 there: wall_order4_zero); the comparisons start at index 1.
  for (std::size_t o = 1; o < e.mean.size(); ++o) {
    const std::size_t last = e.mean[o].size() - 1;
    const double total = p.mean[o][last];
    ASSERT_GT(total, 0.0) << "order index " << o;
    int tested = 0;
    for (std::size_t k = 0; k <= last; ++k) {
      if (k < last && !(p.mean[o][k] >= kTestedShare * total)) continue;
      ++tested;
      const double se = std::sqrt(e.var_of_mean[o][k] + p.var_of_mean[o][k]);
      ASSERT_GT(se, 0.0);
      EXPECT_LT(std::abs(e.mean[o][k] - p.mean[o][k]) / se, 4.5)
          << scene_yaml << " order index " << o << " group " << k << ": ellipsoidal "
          << e.mean[o][k] << " pathtrace " << p.mean[o][k];
    }
    EXPECT_GE(tested, 3);
    EXPECT_LT(std::abs(e.mean[o][last] / total - 1.0), 0.05);
    std::printf("order index %zu: ellipsoidal %.6g +- %.2g, pathtrace %.6g +- %.2g (ratio %.4f)\n",
                o, e.mean[o][last], std::sqrt(e.var_of_mean[o][last]), total,
                std::sqrt(p.var_of_mean[o][last]), e.mean[o][last] / total);
  }
}

TEST(EllipsoidalOrders, AgreesWithPathtracePerOrderOnCorner) {
  expect_agree("corner.yaml", {"capture.grid=[4, 4]"}, 96, 36000, true);
}

TEST(EllipsoidalOrders, AgreesWithPathtracePerOrderOnBoxRoom) {
  expect_agree("box_room.yaml", {"capture.grid=[3, 3]"}, 48, 18000, true);
}

// A single plane interreflects only through the wall: order 5 is l -> x -> w -> x' -> s, and
// the connection at the wall vertex w cannot produce it (connections land on the hidden scene).
const char* kPlane =
    "scene: {objects: [{shape: quad, size: [1.0, 1.0], position: [0, 0, 0.3]}]}\n"
    "wall: {interreflect: true, albedo: 0.9}\n"
    "capture: {grid: [2, 2], extent: [0.2, 0.2]}\n"
    "time: {bins: 48, bin_width: 0.05, start: 1.1}\n"
    "render: {max_bounces: 5, bounces: [5, 5]}\n"
    "ground_truth: {enabled: false}\n";

TEST(EllipsoidalOrders, WallInterreflectionAgreesWithPathtrace) {
  // Orders 4 and 5; order 4 (l -> x -> w -> s) is exactly 0: its last segment lies in the wall.
  expect_agree(kPlane, {"render.bounces=[4, 5]"}, 64, 24000, false);
  const RenderResult r = render(parse(kPlane, {"render.bounces=[4, 5]", "render.method=ellipsoidal",
                                               "render.samples=4"}),
                                {});
  EXPECT_EQ(r.stats.order_energy[0], 0.0);
  EXPECT_GT(r.stats.order_energy[1], 0.0);
}

// ---- exact identities (fast) ----------------------------------------------------------------

std::vector<std::string> small(std::vector<std::string> o = {}) {
  o.insert(o.begin(), {"render.method=ellipsoidal", "render.samples=6", "capture.grid=[3, 3]"});
  return o;
}

TEST(EllipsoidalOrders, PerOrderOutputsSumToTheTotal) {
  const RenderResult r = render(bench_scene("corner.yaml", small()), {});
  ASSERT_EQ(r.order_H.size(), 3u);
  for (std::size_t i = 0; i < r.capture.H.size(); ++i) {
    const double sum = double(r.order_H[0][i]) + r.order_H[1][i] + r.order_H[2][i];
    ASSERT_NEAR(r.capture.H[i], sum, 1e-6 * sum + 1e-30) << i;
  }
  EXPECT_GT(r.stats.order_energy[1], 0.0);
  EXPECT_GT(r.stats.order_energy[2], 0.0);
}

TEST(EllipsoidalOrders, OrderFilterGivesTheFullRendersOrders) {
  const RenderResult full = render(bench_scene("corner.yaml", small()), {});
  const RenderResult only4 = render(bench_scene("corner.yaml", small({"render.bounces=[4, 4]"})), {});
  EXPECT_EQ(only4.capture.H, full.order_H[1]);
  const RenderResult four_five =
      render(bench_scene("corner.yaml", small({"render.bounces=[4, 5]"})), {});
  ASSERT_EQ(four_five.order_H.size(), 2u);
  EXPECT_EQ(four_five.order_H[0], full.order_H[1]);
  EXPECT_EQ(four_five.order_H[1], full.order_H[2]);
  // Order 3 is the max_bounces 3 render, number for number.
  const RenderResult three =
      render(bench_scene("corner.yaml", small({"render.max_bounces=3"})), {});
  ASSERT_TRUE(three.order_H.empty());
  EXPECT_EQ(three.capture.H, full.order_H[0]);
}

TEST(EllipsoidalOrders, DeterministicAcrossThreadCounts) {
  const RenderConfig c = bench_scene("box_room.yaml", small({"render.samples=2"}));
  const RenderResult one = render(c, {1, false}), two = render(c, {2, false});
  EXPECT_EQ(one.capture.H, two.capture.H);
  EXPECT_EQ(one.order_H, two.order_H);
}

TEST(EllipsoidalOrders, ConvexSceneHasExactZerosAboveOrderThree) {
  const std::string sphere =
      "scene: {objects: [{shape: sphere, size: [0.2], position: [0, 0, 0.5], tessellation: 2}]}\n"
      "capture: {grid: [3, 3], extent: [0.3, 0.3]}\n"
      "time: {bins: 48, bin_width: 0.04, start: 0.4}\n"
      "render: {method: ellipsoidal, samples: 4, seed: 9, max_bounces: 5}\n"
      "ground_truth: {enabled: false}\n";
  const RenderResult r = render(parse(sphere, {}), {});
  EXPECT_EQ(r.stats.no_interreflection, "one convex object");
  ASSERT_EQ(r.order_H.size(), 3u);
  for (std::size_t o = 1; o < 3; ++o)
    for (float v : r.order_H[o]) ASSERT_EQ(v, 0.0f);
  const RenderResult r3 = render(parse(sphere, {"render.max_bounces=3"}), {});
  EXPECT_EQ(r.capture.H, r3.capture.H);
}

}  // namespace
}  // namespace ellipsis
