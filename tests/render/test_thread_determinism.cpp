// Determinism across thread counts (docs/reliability.md "Numerics"): for every estimator, every
// capture mode, pathtrace at max_bounces 3 and 4, and with the SPAD sensor model off and on, one
// seed gives bit-identical captures (and sensor means and per-order captures) with 1, 2 and 3
// threads. Each run renders in its own task_arena of that many slots, so that 3 threads really
// run 3 on a 2-core machine. A second seed must change the result, so the comparison is of
// renders that depend on their random numbers (not of empty captures).
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "ellipsis/core/parallel.h"

#include "render/transient_stats.h"

namespace ellipsis {
namespace {

using test::parse;

struct Case {
  std::string method;  // ellipsoidal, pathtrace
  std::string mode;    // confocal, single, exhaustive
  int max_bounces;     // 3 (third-bounce only) or 4 (one interreflection)
  bool spad;           // sensor.model: spad on top of the radiometric render
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  return c.method + "_" + c.mode + "_b" + std::to_string(c.max_bounces) +
         (c.spad ? "_spad" : "_ideal");
}

const char* const kCaptures[] = {
    "capture: {grid: [4, 3], extent: [0.4, 0.3]}\n",
    "capture: {mode: single, laser_spot: [0.2, -0.1], grid: [4, 3], extent: [0.4, 0.3]}\n",
    "capture: {mode: exhaustive, grid: [3, 2], extent: [0.4, 0.3], laser_grid: [2, 2],"
    " laser_extent: [0.4, 0.4]}\n"};

// A sphere in front of two perpendicular quads (a corner, so that order 4 carries light).
RenderConfig config_of(const Case& c, int seed) {
  const int capture = c.mode == "confocal" ? 0 : c.mode == "single" ? 1 : 2;
  std::string text =
      "scene: {objects: [{shape: sphere, size: 0.08, position: [0.05, 0, 0.4], tessellation: 2},"
      " {shape: quad, size: [0.5, 0.5], position: [0, 0, 0.6]},"
      " {shape: quad, size: [0.5, 0.5], position: [0.25, 0, 0.35], rotation: [0, 90, 0]}]}\n" +
      std::string(kCaptures[capture]) + "time: {bins: 64, bin_width: 0.04, start: 0.5}\n" +
      "render: {method: " + c.method + ", samples: " + (c.method == "pathtrace" ? "200" : "6") +
      ", seed: " + std::to_string(seed) + ", max_bounces: " + std::to_string(c.max_bounces) +
      "}\nground_truth: {enabled: false}\n";
  if (c.spad)
    text += "sensor: {model: spad, photons: {peak: 200}, ambient: 0.3, dead_time: 20,"
            " pulses: {count: 100000}, seed: " + std::to_string(seed + 1) + "}\n";
  return parse(text);
}

// The render in an arena of `threads` slots, under a parallelism limit set before the arena asks
// for its workers (the default limit is the core count). `slots` returns the arena's concurrency
// and `ran_on` how many distinct threads ran its render tasks: that one is printed, not asserted,
// since a worker may join late (or not at all) on a loaded machine, and then the render simply
// runs on fewer threads, which determinism must survive just the same.
RenderResult render_with(const RenderConfig& config, int threads, int* slots = nullptr,
                         int* ran_on = nullptr) {
  ThreadLimit limit(threads);
  tbb::task_arena arena(threads);
  RenderResult result;
  arena.execute([&] {
    if (slots) *slots = tbb::this_task_arena::max_concurrency();
    result = render(config, {threads, false});
    if (!ran_on) return;
    std::mutex m;
    std::set<std::thread::id> ids;
    tbb::parallel_for(0, 64 * threads, [&](int) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      std::lock_guard<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
    });
    *ran_on = int(ids.size());
  });
  return result;
}

class ThreadDeterminism : public testing::TestWithParam<Case> {};

TEST_P(ThreadDeterminism, SameSeedGivesBitIdenticalOutputsWithOneTwoAndThreeThreads) {
  const Case& c = GetParam();
  const RenderConfig config = config_of(c, 7);
  const RenderResult one = render_with(config, 1);
  EXPECT_EQ(one.stats.threads, 1);
  double total = 0;
  for (float v : one.capture.H) total += v;
  ASSERT_GT(total, 0.0);
  ASSERT_EQ(one.mean.H.empty(), !c.spad);
  for (int threads : {2, 3}) {
    int slots = 0, ran_on = 0;
    const RenderResult many = render_with(config, threads, &slots, &ran_on);
    EXPECT_EQ(slots, threads);
    std::printf("%d threads requested: tasks ran on %d\n", threads, ran_on);
    EXPECT_TRUE(many.capture.H == one.capture.H) << threads << " threads";
    EXPECT_TRUE(many.mean.H == one.mean.H) << threads << " threads";
    EXPECT_TRUE(many.order_H == one.order_H) << threads << " threads";
  }
  // The comparison is of seed-dependent numbers: another seed changes them.
  EXPECT_FALSE(render_with(config_of(c, 8), 2).capture.H == one.capture.H);
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const char* mode : {"confocal", "single", "exhaustive"})
    for (bool spad : {false, true}) {
      cases.push_back({"ellipsoidal", mode, 3, spad});
      for (int bounces : {3, 4}) cases.push_back({"pathtrace", mode, bounces, spad});
    }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryEstimatorAndMode, ThreadDeterminism, testing::ValuesIn(all_cases()),
                         case_name);

}  // namespace
}  // namespace ellipsis
