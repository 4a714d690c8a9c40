// Per-order output of a streamed (exhaustive) render: the order sink receives each laser spot's
// slab of every order exactly once, and the streamed numbers equal the in-memory render's, the
// sum and every order, number for number (docs/path_orders.md "What is written").
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <utility>

#include "ellipsis/render/renderer.h"

namespace ellipsis {
namespace {

RenderConfig parse(const std::string& text) {
  return parse_render_config(ConfigNode::root(ConfigDocument::load_string(text, "test.yaml")));
}

// Two perpendicular quads (a corner: orders 3 and 4 both carry signal), 2 x 2 lasers x 2 x 2
// sensor spots.
const char* kCornerExhaustive =
    "scene: {objects: [{shape: quad, size: [0.5, 0.5], position: [0, 0, 0.6]},"
    " {shape: quad, size: [0.5, 0.5], position: [0.25, 0, 0.35], rotation: [0, 90, 0]}]}\n"
    "capture: {mode: exhaustive, grid: [2, 2], extent: [0.3, 0.3], laser_grid: [2, 2],"
    " laser_extent: [0.3, 0.3]}\n"
    "time: {bins: 40, bin_width: 0.05, start: 0.5}\n"
    "render: {method: pathtrace, samples: 1500, seed: 3, max_bounces: 4}\n"
    "output: {per_order: true}\n"
    "ground_truth: {enabled: false}\n";

TEST(PerOrderStream, ExhaustiveOrderSlabsEqualTheInMemoryRender) {
  const RenderConfig c = parse(kCornerExhaustive);
  ASSERT_TRUE(renders_by_slab(c));
  const RenderResult memory = render(c, {});
  ASSERT_EQ(memory.order_H.size(), 2u);

  const std::size_t slab = memory.capture.sensor_points() * std::size_t(memory.capture.bins);
  const std::size_t lasers = memory.capture.laser_points();
  std::vector<float> sum(lasers * slab, -1.0f);
  std::vector<std::vector<float>> orders(2, std::vector<float>(lasers * slab, -1.0f));
  std::map<std::pair<std::size_t, int>, int> calls;
  std::vector<std::size_t> sum_before_order;  // the sum's slab arrives before its orders
  const RenderResult streamed = render(
      c, {},
      [&](std::size_t laser, const float* s) {
        std::copy(s, s + slab, sum.begin() + std::ptrdiff_t(laser * slab));
        sum_before_order.push_back(laser);
      },
      [&](std::size_t laser, int order, const float* s) {
        ASSERT_TRUE(order == 3 || order == 4) << order;
        ASSERT_FALSE(sum_before_order.empty());
        EXPECT_EQ(sum_before_order.back(), laser);
        ++calls[{laser, order}];
        std::copy(s, s + slab,
                  orders[std::size_t(order - 3)].begin() + std::ptrdiff_t(laser * slab));
      });
  EXPECT_TRUE(streamed.capture.H.empty());
  EXPECT_TRUE(streamed.order_H.empty());
  ASSERT_EQ(calls.size(), 2 * lasers);
  for (const auto& [key, n] : calls) EXPECT_EQ(n, 1) << key.first << " order " << key.second;

  EXPECT_EQ(sum, memory.capture.H);
  EXPECT_EQ(orders[0], memory.order_H[0]);
  EXPECT_EQ(orders[1], memory.order_H[1]);
  double e4 = 0.0;
  for (float v : orders[1]) e4 += v;
  EXPECT_GT(e4, 0.0);  // the corner interreflects: order 4 is not trivially zero
}

// Without an order sink a streamed render hands over the sum only, as before.
TEST(PerOrderStream, NoOrderSinkStreamsTheSumOnly) {
  const RenderConfig c = parse(kCornerExhaustive);
  std::size_t slabs = 0;
  render(c, {}, [&](std::size_t, const float*) { ++slabs; });
  EXPECT_EQ(slabs, 4u);
}

}  // namespace
}  // namespace ellipsis
