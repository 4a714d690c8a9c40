// Time budgets and work units (render/pass_schedule.h): the fitted pass sizes, the bound on a
// render's duration when one pass is far longer than the budget, reproducibility from the
// pass record whatever the thread count, and unbiasedness of a partial last pass and of the
// floor of a first pass cut short.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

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
         " rotation: [0, 180, 0], scale: 0.052}]}\ncapture: {grid: " +
         grid + ", extent: [1.0, 1.0]}\ntime: {bins: " + std::to_string(bins) +
         ", bin_width: " + std::to_string(1.8 / bins) +
         ", start: 0.9}\nground_truth: {enabled: false}\nrender: " + render + "\n";
}

// The fit: the most samples for which the units left are predicted to end within kFill of the
// time left.
TEST(PassSchedule, FitsTheUnitsLeftToTheTimeLeft) {
  const UnitCost cost{1e-3, 2e-4};  // a unit of s samples: 1 ms + 0.2 ms per sample
  EXPECT_DOUBLE_EQ(cost.seconds(10), 3e-3);
  const long long s = fit_units(cost, 100, 0.9);
  EXPECT_LE(100 * cost.seconds(s), kFill * 0.9);
  EXPECT_GT(100 * cost.seconds(s + 1), kFill * 0.9);
  EXPECT_EQ(fit_units(cost, 100, 0.1), 0);  // not even the setup fits
  EXPECT_EQ(fit_units(UnitCost{0.0, 0.0}, 100, 1.0), 0);
  EXPECT_EQ(fit_units(cost, 0, 1.0), 0);
  // The pilot's timings of a whole pass of 100 blocks: 1.2 s at 1 sample, 0.2 s more a sample.
  const UnitCost p = pilot_cost(1.2, 1.2 + 0.2 * double(kPilotSamples - 1), kPilotSamples, 100);
  EXPECT_NEAR(p.per_sample, 2e-3, 1e-15);
  EXPECT_NEAR(p.setup, 1e-2, 1e-15);
  // A noisy pilot whose second timing is not longer: the per-sample cost stays a share of the
  // mean (a pass planned from it may end early, never run for many budgets).
  const UnitCost noisy = pilot_cost(1.0, 0.9, kPilotSamples, 1);
  EXPECT_GT(noisy.per_sample, 0.2 * 0.9 / double(kPilotSamples));
  EXPECT_GE(noisy.setup, 0.0);
}

// A segment's samples: the fit rounded to the nearest whole sample, so the half sample one
// segment leaves goes to the next fit (floor lost up to a sample in each and the last segments
// made up for all of them).
TEST(PassSchedule, SegmentsRoundTheirFitToTheNearestSample) {
  const UnitCost cost{1e-3, 2e-4};
  // 100 units in 0.9 s: kFill x 9 ms per unit, (8.55 ms - 1 ms) / 0.2 ms = 37.75 samples.
  const double fit = (kFill * 0.9 / 100.0 - cost.setup) / cost.per_sample;
  EXPECT_EQ(nearest_units(cost, 100, 0.9), (long long)std::floor(fit + 0.5));
  EXPECT_EQ(fit_units(cost, 100, 0.9), (long long)std::floor(fit));
  EXPECT_EQ(nearest_units(cost, 100, 0.9), 38);
  EXPECT_EQ(fit_units(cost, 100, 0.9), 37);
  // Below half a sample nothing, never a negative count.
  EXPECT_EQ(nearest_units(UnitCost{1e-3, 1.0}, 1, (1e-3 + 0.49) / kFill), 0);
  EXPECT_EQ(nearest_units(UnitCost{1e-3, 1.0}, 1, (1e-3 + 0.51) / kFill), 1);
  EXPECT_EQ(nearest_units(cost, 100, 0.01), 0);
  EXPECT_EQ(nearest_units(UnitCost{0.0, 0.0}, 100, 1.0), 0);
  EXPECT_EQ(nearest_units(cost, 0, 1.0), 0);
}

// The layout: every block in one segment, visited segment by segment in increasing index; on a
// 64 x 64 confocal scan (a block per scan point) every segment is spread over the rows and
// columns (a block index modulo 16 would give each segment 4 columns only).
TEST(PassSchedule, SegmentsSpreadOverTheScan) {
  const PassLayout few(5);
  ASSERT_EQ(few.segments(), 5u);
  for (std::size_t b = 0; b < 5; ++b) EXPECT_EQ(few.position(b), b);
  const PassLayout scan(4096);
  ASSERT_EQ(scan.segments(), kSegments);
  std::vector<int> seen(4096, 0);
  for (std::size_t g = 0; g < kSegments; ++g) {
    EXPECT_GE(scan.count(g), 200u) << g;
    EXPECT_LE(scan.count(g), 312u) << g;
    std::set<std::size_t> rows, cols;
    for (std::size_t j = scan.start(g); j < scan.start(g) + scan.count(g); ++j) {
      const std::size_t b = scan.order()[j];
      ++seen[b];
      EXPECT_EQ(scan.segment(b), g);
      EXPECT_EQ(scan.position(b), j);
      if (j > scan.start(g)) {
        EXPECT_LT(scan.order()[j - 1], b);
      }
      rows.insert(b / 64);
      cols.insert(b % 64);
    }
    EXPECT_GE(rows.size(), 48u) << g;
    EXPECT_GE(cols.size(), 48u) << g;
  }
  for (int v : seen) ASSERT_EQ(v, 1);
}

TEST(PassSchedule, BlockSamplesOfPartialPassesAndTheFloor) {
  const std::size_t blocks = 40;
  const PassLayout layout(blocks);
  ASSERT_EQ(layout.segments(), 16u);
  ASSERT_GE(layout.count(1), 2u);
  // Pass 0 whole (segment g: g + 1 samples); pass 1: segment 0 whole (10 samples), segment 1
  // (20 samples) for all its blocks but the last.
  std::vector<long long> samples;
  for (long long g = 0; g < 16; ++g) samples.push_back(g + 1);
  samples.push_back(10);
  samples.push_back(20);
  const PassRecord r{blocks, samples, blocks + layout.count(0) + layout.count(1) - 1};
  EXPECT_EQ(r.complete_passes(), 1u);
  const std::vector<long long> got = r.block_samples();
  long long fewest = 1 << 30;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t g = layout.segment(b);
    long long want = (long long)g + 1;
    if (g == 0) want += 10;
    if (g == 1 && layout.position(b) + 1 < layout.start(1) + layout.count(1)) want += 20;
    EXPECT_EQ(got[b], want) << b;
    fewest = std::min(fewest, want);
  }
  EXPECT_EQ(r.min_samples(), fewest);
  // Pass 0 stopped inside segment 1: the blocks it did not reach hold the floor of one sample.
  const PassRecord f{blocks, {3, 4}, layout.count(0) + 1};
  EXPECT_EQ(f.complete_passes(), 0u);
  const std::vector<long long> fg = f.block_samples();
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t pos = layout.position(b);
    const long long want = pos < layout.count(0) ? 3 : pos == layout.count(0) ? 4 : 1;
    EXPECT_EQ(fg[b], want) << b;
  }
  EXPECT_EQ(f.min_samples(), 1);
}

// A unit of known cost: a busy wait of `seconds` (wall clock, so that a preempted unit still
// ends on time unless it is descheduled past its end).
void spin(double seconds) {
  using Clock = std::chrono::steady_clock;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(seconds));
  while (Clock::now() < end) {
  }
}

// run_passes on units whose cost is known (a busy wait of 2 ms + 0.1 ms per sample per block,
// 16 blocks, 1 thread): the fitted segments use most of a 0.6 s budget in one pass, end within
// one unit of it, and give every block the samples of its segments.
TEST(PassSchedule, FittedPassesFillTheBudget) {
  using Clock = std::chrono::steady_clock;
  const std::size_t blocks = kSegments;
  const double setup = 2e-3, per = 1e-4;
  std::vector<long long> got(blocks, 0);
  ThreadLimit one(1);
  PassLimits limits;
  limits.budget_seconds = 0.6;
  const auto t0 = Clock::now();
  const PassRecord r = run_passes(
      blocks, limits, [&](long long s) { return double(blocks) * (setup + double(s) * per); },
      [&](std::uint64_t, std::size_t b, long long s) {
        spin(setup + double(s) * per);
        got[b] += s;
      });
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_LE(took, 0.6 + 0.05);
  // One pass (a segment per block), most of it: a single pass of the whole budget would have
  // (0.6 / 16 - setup) / per = 355 samples.
  EXPECT_EQ(r.samples.size(), kSegments);
  EXPECT_EQ(r.units, blocks);
  EXPECT_GE(r.min_samples(), 250);  // 30 % below, for a loaded machine's late wake-ups
  const std::vector<long long> want = r.block_samples();
  for (std::size_t b = 0; b < blocks; ++b) EXPECT_EQ(got[b], want[b]) << b;

  // A pilot whose timings caught a stall (here: it reports 50x the true setup, so that nothing
  // but the one-sample floor seems to fit): the segments' own timings correct the setup, and the
  // pass still fills the budget.
  {
    const PassRecord stalled = run_passes(
        blocks, limits,
        [&](long long s) { return double(blocks) * (50.0 * setup + double(s) * per); },
        [&](std::uint64_t, std::size_t, long long s) { spin(setup + double(s) * per); });
    ASSERT_EQ(stalled.samples.size(), kSegments);
    EXPECT_EQ(stalled.samples.front(), 1);   // planned from the stalled pilot
    EXPECT_GE(stalled.samples.back(), 250);  // from the segments' own timings
  }

  // A pilot one of whose runs at each count above one caught a stall (4x its time): its timing
  // is the smaller of its runs, so the first segment is planned as from true timings, 336
  // samples (from the stalled runs alone: per sample 13x too large, setup 0.4x, 27 samples).
  {
    std::map<long long, int> runs;
    const PassRecord first_stalled = run_passes(
        blocks, limits,
        [&](long long s) {
          const double t = double(blocks) * (setup + double(s) * per);
          return s > 1 && runs[s]++ == 0 ? 4.0 * t : t;
        },
        [&](std::uint64_t, std::size_t, long long s) { spin(setup + double(s) * per); });
    ASSERT_FALSE(first_stalled.samples.empty());
    EXPECT_GE(first_stalled.samples.front(), 250);
  }

  // With a cost measured before (the next laser spot of an exhaustive capture) the pilot does
  // not run, and the plan is about the same.
  UnitCost model;
  limits.model = &model;
  limits.budget_seconds = 0.2;
  int probes = 0;
  const auto probe = [&](long long s) {
    ++probes;
    return double(blocks) * (setup + double(s) * per);
  };
  const auto unit = [&](std::uint64_t, std::size_t, long long s) { spin(setup + double(s) * per); };
  run_passes(blocks, limits, probe, unit);
  EXPECT_GT(probes, 0);
  EXPECT_GT(model.per_sample, 0.0);
  probes = 0;
  const UnitCost carried = model;
  const PassRecord again = run_passes(blocks, limits, probe, unit);
  EXPECT_EQ(probes, 0);
  // The first segment is planned from the carried cost alone: its fit for the whole budget (one
  // sample either way for the microseconds between the call and the plan). A wall-clock bound
  // here ((0.2 / 16 - setup) / per = 105 samples, >= 70 asserted) failed once on a loaded CI
  // machine at 69: the carried cost had itself been measured under that load.
  ASSERT_FALSE(again.samples.empty());
  EXPECT_NEAR(double(again.samples[0]), double(nearest_units(carried, blocks, 0.2)), 1.0);
  EXPECT_GE(again.min_samples(), 1);
}

// A pilot whose 1-sample timing is 22 % long in both runs, on units whose setup is 3x a
// sample's (the bunny's ratio: 30 ms + s x 10 ms, 16 blocks, 1 thread) and a budget where 2
// samples fit (0.95 x 0.85 s / 16 = 50.5 ms a unit): its setup comes out 34 % too large (40 ms)
// and its plan, 1.2 samples, rounds to 1. The segments bound the setup by what a unit took less
// the pilot's slope times its samples, so the later segments plan as after a true pilot. (Bounded
// by what a unit took alone, 1-sample segments could not correct that setup: 5 of 16 segments
// at one sample, then up to 4 to catch up.) Compared with a true pilot's render rather than with
// fixed counts, so that a loaded machine, which lengthens both, does not fail it.
TEST(PassSchedule, LongOneSampleTimingDoesNotHoldThePlanAtOne) {
  const std::size_t blocks = kSegments;
  const double setup = 30e-3, per = 10e-3;
  ThreadLimit one(1);
  PassLimits limits;
  limits.budget_seconds = 0.85;
  const auto unit = [&](std::uint64_t, std::size_t, long long s) { spin(setup + double(s) * per); };
  const auto render = [&](double one_sample_factor) {
    return run_passes(
        blocks, limits,
        [&](long long s) {
          const double t = double(blocks) * (setup + double(s) * per);
          return s == 1 ? one_sample_factor * t : t;
        },
        unit);
  };
  const auto ones = [](const PassRecord& r) {
    return std::count(r.samples.begin(), r.samples.end(), 1ll);
  };
  const PassRecord truthful = render(1.0), long_first = render(1.22);
  ASSERT_FALSE(long_first.samples.empty());
  EXPECT_EQ(long_first.samples[0], 1);  // planned from the pilot alone
  EXPECT_LE(ones(long_first), ones(truthful) + 1) << "segments planned at one sample";
}

// A last segment that runs late (its units 1.3x the cost the earlier ones measured, as when the
// machine slows near the end): the first pass claims on past the budget, up to kDeadlineGrace of
// it, so the segment's blocks keep their planned samples instead of the one-sample floor, and the
// render ends within B (1 + kDeadlineGrace) plus a unit. 160 blocks (10 per segment), 0.5 ms + s
// x 0.05 ms a unit, 1 thread, a 1 s budget: ~110 samples a unit, the last segment ~15 ms (1.5 %
// of B) late, which a deadline at B cut (its last blocks at one sample: checked). The end's slack
// is 30 ms: a unit (~6 ms) and the scheduling of a loaded machine (beside another test under
// `ctest -j2` a slack of 10 ms failed once).
TEST(PassSchedule, ALateLastSegmentFinishesWithinTheGrace) {
  using Clock = std::chrono::steady_clock;
  const std::size_t blocks = 10 * kSegments;
  const double setup = 0.5e-3, per = 0.05e-3;
  const PassLayout layout(blocks);
  ThreadLimit one(1);
  PassLimits limits;
  limits.budget_seconds = 1.0;
  const auto t0 = Clock::now();
  const PassRecord r = run_passes(
      blocks, limits, [&](long long s) { return double(blocks) * (setup + double(s) * per); },
      [&](std::uint64_t, std::size_t b, long long s) {
        const double t = setup + double(s) * per;
        spin(layout.segment(b) == kSegments - 1 ? 1.3 * t : t);
      });
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_GE(r.samples.size(), kSegments);
  EXPECT_GE(r.units, blocks);              // the first pass whole
  EXPECT_GT(r.min_samples(), 50);          // no block at the floor
  EXPECT_GT(took, limits.budget_seconds);  // it did run late
  EXPECT_LE(took, limits.budget_seconds * (1.0 + kDeadlineGrace) + 0.03);
}

// One pass of 2^20 samples per bin would take hours; the budget still holds (the first pass, one
// sample per bin, is far shorter than it). Bound: B + 10 %, plus 50 ms for the threads to see it.
TEST(TimeBudget, HoldsWhenOnePassIsLongerThanTheBudget) {
#ifdef ELLIPSIS_TEST_UNDER_ASAN
  // The sanitized first pass alone takes several seconds (9.8 s in one .ci/sanitize run).
  GTEST_SKIP() << "wall time is not the program's under AddressSanitizer";
#endif
  const double budget = 1.0;
  const RenderConfig c =
      parse(bunny("[16, 16]", 128, "{method: ellipsoidal, samples: 1048576, time_budget: 1.0}"),
            ELLIPSIS_SOURCE_DIR);
  const RenderResult r = render(c, {2, false});
  EXPECT_LE(r.stats.seconds_render, 1.1 * budget + 0.05);
  EXPECT_GE(r.stats.seconds_render, 0.5 * budget);  // the budget is used
  // Fitted: at most two passes (the setup is not repeated often).
  EXPECT_LE(r.stats.pass_samples.size(), 2 * kSegments);
  // CPU of the passes: positive, and at most what 2 threads can burn in that wall time.
  EXPECT_GT(r.stats.cpu_seconds_render, 0.0);
  EXPECT_LE(r.stats.cpu_seconds_render, 2.0 * r.stats.seconds_render + 0.05);
  EXPECT_GE(r.stats.samples_per_point, 1);        // every pair sampled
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
    // A unit count is a pass record's half: alone it is refused, not taken for one pass.
    RenderOptions half{1, false};
    half.work_units = units;
    EXPECT_THROW(render(c, half), std::invalid_argument) << method;
    // However loaded the machine, also fixed passes with a partial fourth one, and a first pass
    // cut short (the blocks it did not reach get the one-sample floor).
    for (const std::uint64_t u : {std::uint64_t(3 * 64 + 17), std::uint64_t(40)}) {
      RenderOptions one{1, false}, two{2, false};
      for (int i = 0; i < 4 * int(kSegments); ++i) one.pass_samples.push_back(1 + i % 3);
      two.pass_samples = one.pass_samples;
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
  // 4 blocks, so 4 segments of one block. 10 units: 2 passes for all (1, 2, 1, 2 samples, then
  // 2, 1, 2, 1), a third for pairs 0 and 1 (4, 3). 2 units: pairs 2 and 3 hold the floor.
  const PassRecord records[] = {{4, {1, 2, 1, 2, 2, 1, 2, 1, 4, 3}, 10}, {4, {6, 5}, 2}};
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
