// Time budgets and work units (render/pass_schedule.h): the fitted pass sizes, the bound on a
// render's duration when one pass is far longer than the budget, reproducibility from the
// pass record whatever the thread count, and unbiasedness of a partial last pass and of the
// floor of a first pass cut short.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "ellipsis/core/parallel.h"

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

// The fit: the most samples whose predicted pass ends within kFill of the time left.
TEST(PassSchedule, FitsThePassToTheTimeLeft) {
  const PassCost cost{1.0, 0.2};  // a pass of s samples: 1 s + 0.2 s per sample
  EXPECT_DOUBLE_EQ(cost.seconds(10), 3.0);
  const long long s = fit_pass(cost, 9.0);
  EXPECT_LE(cost.seconds(s), kFill * 9.0);
  EXPECT_GT(cost.seconds(s + 1), kFill * 9.0);
  EXPECT_EQ(fit_pass(cost, 1.0), 0);  // not even the setup fits
  EXPECT_EQ(fit_pass(PassCost{0.0, 0.0}, 1.0), 0);
  // The pilot's two timings: 1.2 s at 1 sample, 2.6 s at kPilotSamples: 0.2 s a sample.
  const PassCost p = pilot_cost(1.2, 1.2 + 0.2 * double(kPilotSamples - 1));
  EXPECT_NEAR(p.per_sample, 0.2, 1e-12);
  EXPECT_NEAR(p.setup, 1.0, 1e-12);
  // A noisy pilot whose second timing is not longer: the per-sample cost stays a share of the
  // mean (a pass planned from it may end early, never run for many budgets).
  const PassCost noisy = pilot_cost(1.0, 0.9);
  EXPECT_GT(noisy.per_sample, 0.2 * 0.9 / double(kPilotSamples));
  EXPECT_GE(noisy.setup, 0.0);
}

TEST(PassSchedule, BlockSamplesOfPartialPassesAndTheFloor) {
  // 4 blocks, passes of 5, 7, 9 samples; 10 units: every block two passes, blocks 0-1 a third.
  const PassRecord r{4, {5, 7, 9}, 10};
  EXPECT_EQ(r.complete_passes(), 2u);
  EXPECT_EQ(r.block_samples(0), 21);
  EXPECT_EQ(r.block_samples(1), 21);
  EXPECT_EQ(r.block_samples(2), 12);
  EXPECT_EQ(r.min_samples(), 12);
  // Pass 0 stopped after 3 of 4 blocks: the last holds the floor of one sample.
  const PassRecord f{4, {6}, 3};
  EXPECT_EQ(f.complete_passes(), 0u);
  EXPECT_EQ(f.block_samples(2), 6);
  EXPECT_EQ(f.block_samples(3), 1);
  EXPECT_EQ(f.min_samples(), 1);
}

// run_passes on units whose cost is known (a busy wait of 2 ms + 0.1 ms per sample per block,
// 20 blocks, 1 thread of work each): the fitted passes use most of a 0.6 s budget in few
// passes, end within one unit of it, and give every block the samples of its passes.
TEST(PassSchedule, FittedPassesFillTheBudget) {
  using Clock = std::chrono::steady_clock;
  const std::size_t blocks = 20;
  auto spin = [](double seconds) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(seconds));
    while (Clock::now() < end) {
    }
  };
  const double setup = 2e-3, per = 1e-4;
  std::vector<long long> got(blocks, 0);
  ThreadLimit one(1);
  PassLimits limits;
  limits.budget_seconds = 0.6;
  const auto t0 = Clock::now();
  const PassRecord r = run_passes(
      blocks, limits,
      [&](long long s) { return double(blocks) * (setup + double(s) * per); },
      [&](std::uint64_t, std::size_t b, long long s) {
        spin(setup + double(s) * per);
        got[b] += s;
      });
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_LE(took, 0.6 + 0.05);
  ASSERT_FALSE(r.samples.empty());
  EXPECT_LE(r.samples.size(), 4u);
  // One pass of the whole budget: (0.6 / 20 - setup) / per = 280 samples.
  EXPECT_GE(r.min_samples(), 200);
  for (std::size_t b = 0; b < blocks; ++b) EXPECT_EQ(got[b], r.block_samples(b)) << b;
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
  EXPECT_GE(r.stats.seconds_render, 0.5 * budget);  // the budget is used
  EXPECT_LE(r.stats.pass_samples.size(), 5u);       // fitted: the setup is not repeated often
  // CPU of the passes: positive, and at most what 2 threads can burn in that wall time.
  EXPECT_GT(r.stats.cpu_seconds_render, 0.0);
  EXPECT_LE(r.stats.cpu_seconds_render, 2.0 * r.stats.seconds_render + 0.05);
  EXPECT_GE(r.stats.samples_per_point, 1);  // every pair sampled
  EXPECT_LT(r.stats.samples_per_point, 1048576);  // no pass of render.samples was reached
  double total = 0;
  for (float v : r.capture.H) {
    ASSERT_TRUE(std::isfinite(v));
    total += v;
  }
  EXPECT_GT(total, 0.0);
}

// The pass record fixes the result: a budget render on 2 threads, then the same passes and units
// on 1 and on 2 threads without a budget, bit for bit; render.samples does not limit the budget.
TEST(TimeBudget, SamePassesSameResultWhateverTheThreads) {
  for (const std::string method : {"ellipsoidal", "pathtrace"}) {
    RenderConfig c = parse(
        bunny("[8, 8]", 64, "{method: " + method + ", samples: 1, time_budget: 0.3, seed: 5}"),
        ELLIPSIS_SOURCE_DIR);
    const RenderResult timed = render(c, {2, false});
    const std::uint64_t units = timed.stats.work_units;
    ASSERT_GE(units, 1u) << method;
    ASSERT_FALSE(timed.stats.pass_samples.empty()) << method;
    EXPECT_GT(timed.stats.samples_per_point, 1) << method;
    c.render.time_budget = 0;
    for (int threads : {1, 2}) {
      RenderOptions o{threads, false};
      o.pass_samples = timed.stats.pass_samples;
      o.work_units = units;
      const RenderResult again = render(c, o);
      EXPECT_EQ(again.stats.work_units, units) << method;
      EXPECT_EQ(again.stats.pass_samples, timed.stats.pass_samples) << method;
      EXPECT_TRUE(again.capture.H == timed.capture.H) << method << ", " << threads << " threads";
    }
    // However loaded the machine, also fixed passes with a partial fourth one, and a first pass
    // cut short (the blocks it did not reach get the one-sample floor).
    for (const std::uint64_t u : {std::uint64_t(3 * 64 + 17), std::uint64_t(40)}) {
      RenderOptions one{1, false}, two{2, false};
      one.pass_samples = two.pass_samples = {3, 1, 2, 4};
      one.work_units = two.work_units = u;
      EXPECT_TRUE(render(c, one).capture.H == render(c, two).capture.H) << method << " " << u;
    }
  }
}

// A render whose last pass is partial (some pairs one pass more than others), or whose first
// pass was cut short (the rest at the one-sample floor), estimates the same bins as the plain
// one-pass render: per-bin z-tests per pair over independent seeds.
TEST(TimeBudget, PartialLastPassIsUnbiased) {
  const RenderConfig c =
      parse(bunny("[2, 2]", 40, "{method: ellipsoidal, samples: 8}"), ELLIPSIS_SOURCE_DIR);
  const int seeds = 16, bins = c.time.bins;
  const std::vector<BinStats> plain = test::replicate_pairs(c, 16);
  // 4 blocks. Passes of 1, 2, 4 samples, 10 units: 2 passes for all, a third for pairs 0 and 1.
  // One pass of 6 samples, 2 units: pairs 2 and 3 hold the floor.
  const PassRecord records[] = {{4, {1, 2, 4}, 10}, {4, {6}, 2}};
  for (const PassRecord& rec : records) {
    std::vector<double> s1(4 * std::size_t(bins), 0), s2(s1.size(), 0);
    for (int r = 0; r < seeds; ++r) {
      RenderConfig cr = c;
      cr.render.seed = 2000 + r;
      RenderOptions o{2, false};
      o.pass_samples = rec.samples;
      o.work_units = rec.units;
      const RenderResult res = render(cr, o);
      ASSERT_EQ(res.stats.passes, (long long)rec.complete_passes());
      ASSERT_EQ(res.stats.samples_per_point, rec.min_samples());
      for (std::size_t i = 0; i < s1.size(); ++i) {
        s1[i] += res.capture.H[i];
        s2[i] += double(res.capture.H[i]) * res.capture.H[i];
      }
    }
    for (std::size_t p = 0; p < 4; ++p) {
      BinStats got{std::vector<double>(bins), std::vector<double>(bins)};
      for (int k = 0; k < bins; ++k) {
        const std::size_t i = p * bins + k;
        got.mean[k] = s1[i] / seeds;
        got.se[k] = std::sqrt(
            std::max(0.0, (s2[i] / seeds - got.mean[k] * got.mean[k]) * seeds / (seeds - 1)) /
            seeds);
      }
      expect_same_mean(got, plain[p],
                       "pair " + std::to_string(p) + ", " + std::to_string(rec.units) + " units");
    }
  }
}

}  // namespace
}  // namespace ellipsis
