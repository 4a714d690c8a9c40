// Time budgets and work units (render/pass_schedule.h): the pass schedule, the bound on a
// render's duration when one pass is far longer than the budget, reproducibility from the
// number of units done whatever the thread count, and unbiasedness of a partial last pass.
#include <gtest/gtest.h>

#include <cmath>

#include "ellipsis/render/pass_schedule.h"
#include "ellipsis/render/renderer.h"
#include "render/transient_stats.h"
#include "sanitizer.h"

namespace ellipsis {
namespace {

using test::BinStats;
using test::expect_same_mean;
using test::parse;

std::string bunny(const std::string& grid, int bins, const std::string& render) {
  return "scene: {objects: [{shape: mesh, mesh: configs/meshes/bunny.obj, position: [0, 0, 0.7],"
         " rotation: [0, 180, 0], scale: 0.052}]}\ncapture: {grid: " + grid +
         ", extent: [1.0, 1.0]}\ntime: {bins: " + std::to_string(bins) +
         ", bin_width: " + std::to_string(1.8 / bins) +
         ", start: 0.9}\nground_truth: {enabled: false}\nrender: " + render + "\n";
}

TEST(PassSchedule, GrowsFromOneSampleToTheCap) {
  const PassSchedule plain(8, 100, false);
  EXPECT_EQ(plain.samples(0), 8);
  EXPECT_EQ(plain.total(3), 24);
  // 100 blocks: g = 1, the passes double up to the cap.
  const PassSchedule fast(64, 100, true);
  const long long want[] = {1, 2, 4, 8, 16, 32, 64, 64};
  long long sum = 0;
  for (std::uint64_t p = 0; p < 8; ++p) {
    EXPECT_EQ(fast.samples(p), want[p]) << p;
    sum += want[p];
    EXPECT_EQ(fast.total(p + 1), sum);
  }
  // One block: g = 0.05, every pass at least one sample more, each within 5 % + 1 of the last.
  const PassSchedule slow(1000000, 1, true);
  for (std::uint64_t p = 1; p < 200; ++p) {
    EXPECT_GT(slow.samples(p), slow.samples(p - 1));
    EXPECT_LE(double(slow.samples(p)), std::ceil(1.05 * double(slow.samples(p - 1))) + 1);
  }
  // Partial last pass: the first units % blocks blocks have one pass more.
  EXPECT_EQ(fast.passes_of_block(250, 49), 3u);
  EXPECT_EQ(fast.passes_of_block(250, 50), 2u);
}

// One pass of 2^20 samples per bin would take hours; the budget still holds (the first pass, one
// sample per bin, is far shorter than it). Bound: B + 10 %, plus 50 ms for the threads to see it.
TEST(TimeBudget, HoldsWhenOnePassIsLongerThanTheBudget) {
#ifdef ELLIPSIS_TEST_UNDER_ASAN
  // The sanitized first pass alone takes several seconds (9.8 s in one .ci/sanitize run).
  GTEST_SKIP() << "wall time is not the program's under AddressSanitizer";
#endif
  const double budget = 1.0;
  const RenderConfig c = parse(
      bunny("[16, 16]", 128, "{method: ellipsoidal, samples: 1048576, time_budget: 1.0}"),
      ELLIPSIS_SOURCE_DIR);
  const RenderResult r = render(c, {2, false});
  EXPECT_LE(r.stats.seconds_render, 1.1 * budget + 0.05);
  EXPECT_GE(r.stats.seconds_render, budget);
  // CPU of the passes: positive, and at most what 2 threads can burn in that wall time.
  EXPECT_GT(r.stats.cpu_seconds_render, 0.0);
  EXPECT_LE(r.stats.cpu_seconds_render, 2.0 * r.stats.seconds_render + 0.05);
  EXPECT_GE(r.stats.passes, 1);  // the first pass (1 sample) always completes
  EXPECT_LT(r.stats.samples_per_point, 1048576);  // no pass of render.samples was reached
  double total = 0;
  for (float v : r.capture.H) {
    ASSERT_TRUE(std::isfinite(v));
    total += v;
  }
  EXPECT_GT(total, 0.0);
}

// The units done fix the result: a budget render on 2 threads, then the same number of units on
// 1 and on 2 threads without a budget (no kept connections either), bit for bit.
TEST(TimeBudget, SameUnitsSameResultWhateverTheThreads) {
  for (const std::string method : {"ellipsoidal", "pathtrace"}) {
    const std::string samples = method == "pathtrace" ? "64" : "16";
    RenderConfig c = parse(bunny("[8, 8]", 64,
                                 "{method: " + method + ", samples: " + samples +
                                     ", time_budget: 0.3, seed: 5}"),
                           ELLIPSIS_SOURCE_DIR);
    const RenderResult timed = render(c, {2, false});
    const std::uint64_t units = timed.stats.work_units;
    ASSERT_GE(units, 64u) << method;  // at least the first pass
    c.render.time_budget = 0;
    for (int threads : {1, 2}) {
      RenderOptions o{threads, false};
      o.work_units = units;
      const RenderResult again = render(c, o);
      EXPECT_EQ(again.stats.work_units, units) << method;
      EXPECT_TRUE(again.capture.H == timed.capture.H) << method << ", " << threads << " threads";
    }
    // However loaded the machine, also a fixed count with a partial fourth pass.
    RenderOptions one{1, false}, two{2, false};
    one.work_units = two.work_units = 3 * 64 + 17;
    EXPECT_TRUE(render(c, one).capture.H == render(c, two).capture.H) << method;
  }
}

// A render whose last pass is partial (some pairs one pass more than others) estimates the
// same bins as the plain one-pass render: per-bin z-tests per pair over independent seeds.
TEST(TimeBudget, PartialLastPassIsUnbiased) {
  const RenderConfig c =
      parse(bunny("[2, 2]", 40, "{method: ellipsoidal, samples: 8}"), ELLIPSIS_SOURCE_DIR);
  const int seeds = 16, bins = c.time.bins;
  // 4 blocks: 2 passes for all, a third for pairs 0 and 1 (passes of 1, 2, 4 samples).
  std::vector<double> s1(4 * std::size_t(bins), 0), s2(s1.size(), 0);
  for (int r = 0; r < seeds; ++r) {
    RenderConfig cr = c;
    cr.render.seed = 2000 + r;
    RenderOptions o{2, false};
    o.work_units = 10;
    const RenderResult res = render(cr, o);
    ASSERT_EQ(res.stats.passes, 2);
    for (std::size_t i = 0; i < s1.size(); ++i) {
      s1[i] += res.capture.H[i];
      s2[i] += double(res.capture.H[i]) * res.capture.H[i];
    }
  }
  const std::vector<BinStats> plain = test::replicate_pairs(c, 16);
  for (std::size_t p = 0; p < 4; ++p) {
    BinStats got{std::vector<double>(bins), std::vector<double>(bins)};
    for (int k = 0; k < bins; ++k) {
      const std::size_t i = p * bins + k;
      got.mean[k] = s1[i] / seeds;
      got.se[k] = std::sqrt(
          std::max(0.0, (s2[i] / seeds - got.mean[k] * got.mean[k]) * seeds / (seeds - 1)) / seeds);
    }
    expect_same_mean(got, plain[p], "pair " + std::to_string(p));
  }
}

}  // namespace
}  // namespace ellipsis
