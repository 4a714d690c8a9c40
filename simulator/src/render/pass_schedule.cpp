// Passes and work units (pass_schedule.h): the pass record, the fitted pass sizes and the
// in-order claiming of a pass's units by the threads.
#include "ellipsis/render/pass_schedule.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "ellipsis/core/parallel.h"

namespace ellipsis {

namespace {

using Clock = std::chrono::steady_clock;

// No pass is planned beyond this many samples (far beyond any budget; keeps the sums exact).
constexpr long long kSampleCeiling = 1ll << 40;
// A measured per-sample cost is not believed below this share of the mean seconds per sample of
// the timing it came from: the setup is estimated from a difference of two timings, and a noisy
// difference must not plan a pass many times longer than the budget (too high a cost only makes
// a pass end early, and the next pass fills the rest).
constexpr double kMinPerSampleShare = 0.25;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

using Unit = std::function<void(std::uint64_t, std::size_t, long long)>;

// Blocks [begin, end) of pass `pass` at s samples, claimed in order by the threads. With a
// deadline the claiming stops once it is reached; a claimed unit is always finished, so the
// blocks done are [begin, returned).
std::size_t run_pass(std::size_t begin, std::size_t end, std::uint64_t pass, long long s,
                     const Clock::time_point* deadline, const Unit& unit) {
  std::atomic<std::size_t> next{begin};
  std::atomic<bool> stop{false};
  auto worker = [&](std::size_t) {
    for (;;) {
      if (deadline && (stop.load(std::memory_order_relaxed) || Clock::now() >= *deadline)) {
        stop.store(true, std::memory_order_relaxed);
        return;
      }
      const std::size_t b = next.fetch_add(1, std::memory_order_relaxed);
      if (b >= end) return;
      unit(pass, b, s);
    }
  };
  const int workers = std::max(1, tbb::this_task_arena::max_concurrency());
  parallel_for(std::size_t(workers), worker);
  return std::min(next.load(), end);
}

PassRecord replay(std::size_t blocks, const PassRecord& r, const Unit& unit) {
  PassRecord done{blocks, {}, 0};
  for (std::size_t p = 0; p < r.samples.size(); ++p) {
    const std::uint64_t before = std::uint64_t(p) * blocks;
    if (r.units <= before && p > 0) break;
    const std::size_t n = std::size_t(std::min<std::uint64_t>(blocks, r.units - before));
    done.samples.push_back(r.samples[p]);
    done.units += run_pass(0, n, p, r.samples[p], nullptr, unit);
    if (n < blocks) {
      if (p == 0) run_pass(n, blocks, 0, 1, nullptr, unit);  // the floor
      break;
    }
  }
  return done;
}

}  // namespace

long long PassRecord::block_samples(std::size_t b) const {
  if (samples.empty() || blocks == 0) return 0;
  if (units < blocks) return b < units ? samples[0] : 1;
  const std::uint64_t passes = units / blocks + (b < units % blocks ? 1 : 0);
  long long sum = 0;
  for (std::uint64_t p = 0; p < passes && p < samples.size(); ++p) sum += samples[p];
  return sum;
}

long long PassRecord::min_samples() const {
  long long m = block_samples(0);
  for (std::size_t b = 1; b < blocks; ++b) m = std::min(m, block_samples(b));
  return m;
}

long long fit_pass(const PassCost& cost, double seconds_left) {
  const double room = kFill * seconds_left - cost.setup;
  if (!(room > 0.0) || !(cost.per_sample > 0.0)) return 0;
  return (long long)std::min(std::floor(room / cost.per_sample), double(kSampleCeiling));
}

PassCost pilot_cost(double t1, double t8) {
  PassCost c;
  const double mean = std::max(t8, 1e-9) / double(kPilotSamples);
  c.per_sample = std::max((t8 - t1) / double(kPilotSamples - 1), kMinPerSampleShare * mean);
  c.setup = std::max(0.0, t1 - c.per_sample);
  return c;
}

PassRecord run_passes(std::size_t blocks, const PassLimits& limits,
                      const std::function<double(long long)>& probe, const Unit& unit) {
  if (limits.replay) return replay(blocks, *limits.replay, unit);
  PassRecord rec{blocks, {}, 0};
  if (blocks == 0) return rec;
  if (!(limits.budget_seconds > 0.0)) {
    const long long s = std::clamp(limits.samples, 1ll, kSampleCeiling);
    rec.samples.push_back(s);
    rec.units = run_pass(0, blocks, 0, s, nullptr, unit);
    return rec;
  }
  const auto t0 = Clock::now();
  const auto deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limits.budget_seconds));
  // The pilot: once to touch the threads' buffers, then the two timings.
  probe(1);
  PassCost cost = pilot_cost(probe(1), probe(kPilotSamples));
  for (std::uint64_t p = 0;; ++p) {
    const double left = limits.budget_seconds - seconds_since(t0);
    const long long s = p == 0 ? std::max(1ll, fit_pass(cost, left)) : fit_pass(cost, left);
    if (s < 1) break;
    rec.samples.push_back(s);
    const auto tp = Clock::now();
    const std::size_t done = run_pass(0, blocks, p, s, &deadline, unit);
    rec.units += done;
    if (done < blocks) {
      if (p == 0) run_pass(done, blocks, 0, 1, nullptr, unit);  // the floor
      break;
    }
    // The next pass with the per-sample cost this one measured (the pilot's setup kept).
    const double t = seconds_since(tp);
    cost.per_sample =
        std::max((t - cost.setup) / double(s), kMinPerSampleShare * t / double(s));
  }
  return rec;
}

}  // namespace ellipsis
