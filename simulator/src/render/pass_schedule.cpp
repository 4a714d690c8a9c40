// Passes and work units (pass_schedule.h): the pass record, the fitted segment sizes and the
// in-order claiming of a segment's units by the threads.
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

// Positions [begin, end) of segment g of pass `pass` (block g + K j at position j) at s samples,
// claimed in order by the threads. With a deadline the claiming stops once it is reached; a
// claimed unit is always finished, so the positions done are [begin, returned).
std::size_t run_segment(std::size_t g, std::size_t k, std::size_t begin, std::size_t end,
                        std::uint64_t pass, long long s, const Clock::time_point* deadline,
                        const Unit& unit) {
  std::atomic<std::size_t> next{begin};
  std::atomic<bool> stop{false};
  auto worker = [&](std::size_t) {
    for (;;) {
      if (deadline && (stop.load(std::memory_order_relaxed) || Clock::now() >= *deadline)) {
        stop.store(true, std::memory_order_relaxed);
        return;
      }
      const std::size_t j = next.fetch_add(1, std::memory_order_relaxed);
      if (j >= end) return;
      unit(pass, g + k * j, s);
    }
  };
  const int workers = std::max(1, tbb::this_task_arena::max_concurrency());
  parallel_for(std::size_t(workers), worker);
  return std::min(next.load(), end);
}

// The floor: one sample for every block of pass 0 after segment g's first `done` blocks.
void run_floor(const PassRecord& r, std::size_t g, std::size_t done, const Unit& unit) {
  const std::size_t k = r.segments();
  run_segment(g, k, done, r.segment_blocks(g), 0, 1, nullptr, unit);
  for (std::size_t h = g + 1; h < k; ++h) run_segment(h, k, 0, r.segment_blocks(h), 0, 1, nullptr, unit);
}

PassRecord replay(std::size_t blocks, const PassRecord& want, const Unit& unit) {
  PassRecord done{blocks, {}, 0};
  const std::size_t k = done.segments();
  for (std::size_t i = 0; i < want.samples.size() && done.units < want.units; ++i) {
    const std::size_t g = i % k;
    const std::uint64_t pass = i / k;
    const std::size_t n = std::size_t(
        std::min<std::uint64_t>(done.segment_blocks(g), want.units - done.units));
    done.samples.push_back(want.samples[i]);
    done.units += run_segment(g, k, 0, n, pass, want.samples[i], nullptr, unit);
    if (n < done.segment_blocks(g)) {
      if (pass == 0) run_floor(done, g, n, unit);
      return done;
    }
  }
  // A record that stops inside pass 0 at a segment's end: the floor for the segments left.
  if (done.units < blocks && !done.samples.empty())
    run_floor(done, done.samples.size() - 1, done.segment_blocks(done.samples.size() - 1), unit);
  else if (done.samples.empty())
    run_floor(done, 0, 0, unit);
  return done;
}

}  // namespace

std::size_t PassRecord::segments() const { return std::min(kSegments, std::max<std::size_t>(blocks, 1)); }

std::size_t PassRecord::segment_blocks(std::size_t g) const {
  const std::size_t k = segments();
  return g < blocks ? (blocks - g + k - 1) / k : 0;
}

std::size_t PassRecord::segment_start(std::size_t g) const {
  std::size_t s = 0;
  for (std::size_t h = 0; h < g; ++h) s += segment_blocks(h);
  return s;
}

long long PassRecord::block_samples(std::size_t b) const {
  if (blocks == 0) return 0;
  const std::size_t k = segments(), g = b % k;
  const std::size_t pos = segment_start(g) + b / k;  // in a pass's visiting order
  if (units < blocks) return pos < units && g < samples.size() ? samples[g] : 1;
  const std::uint64_t passes = units / blocks + (pos < units % blocks ? 1 : 0);
  long long sum = 0;
  for (std::uint64_t p = 0; p < passes && p * k + g < samples.size(); ++p) sum += samples[p * k + g];
  return sum;
}

long long PassRecord::min_samples() const {
  if (blocks == 0) return 0;
  long long m = block_samples(0);
  for (std::size_t b = 1; b < blocks; ++b) m = std::min(m, block_samples(b));
  return m;
}

long long fit_units(const UnitCost& cost, std::size_t units, double seconds_left) {
  if (units == 0) return 0;
  const double room = kFill * seconds_left / double(units) - cost.setup;
  if (!(room > 0.0) || !(cost.per_sample > 0.0)) return 0;
  return (long long)std::min(std::floor(room / cost.per_sample), double(kSampleCeiling));
}

UnitCost pilot_cost(double t1, double t8, std::size_t blocks) {
  const double n = double(std::max<std::size_t>(blocks, 1));
  UnitCost c;
  const double mean = std::max(t8, 1e-12) / double(kPilotSamples);
  c.per_sample = std::max((t8 - t1) / double(kPilotSamples - 1), kMinPerSampleShare * mean) / n;
  c.setup = std::max(0.0, t1 / n - c.per_sample);
  return c;
}

PassRecord run_passes(std::size_t blocks, const PassLimits& limits,
                      const std::function<double(long long)>& probe, const Unit& unit) {
  if (limits.replay) return replay(blocks, *limits.replay, unit);
  PassRecord rec{blocks, {}, 0};
  if (blocks == 0) return rec;
  const std::size_t k = rec.segments();
  if (!(limits.budget_seconds > 0.0)) {
    const long long s = std::clamp(limits.samples, 1ll, kSampleCeiling);
    for (std::size_t g = 0; g < k; ++g) {
      rec.samples.push_back(s);
      rec.units += run_segment(g, k, 0, rec.segment_blocks(g), 0, s, nullptr, unit);
    }
    return rec;
  }
  const auto t0 = Clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(limits.budget_seconds));
  // The pilot: once to touch the threads' buffers, then the two timings.
  probe(1);
  const double t1 = probe(1);
  UnitCost cost = pilot_cost(t1, probe(kPilotSamples), blocks);
  // What the segments done measured: seconds, units, and units x samples.
  double measured = 0.0, units_done = 0.0, unit_samples = 0.0;
  for (std::size_t i = 0;; ++i) {
    const std::size_t g = i % k;
    const std::uint64_t pass = i / k;
    const std::size_t n = rec.segment_blocks(g);
    // Plan the rest of this pass (this segment and the ones after it) into the time left.
    const double left = limits.budget_seconds - seconds_since(t0);
    long long s = fit_units(cost, blocks - rec.segment_start(g), left);
    if (pass == 0) s = std::max(s, 1ll);
    if (s < 1) break;
    rec.samples.push_back(s);
    const auto ts = Clock::now();
    const std::size_t done = run_segment(g, k, 0, n, pass, s, &deadline, unit);
    rec.units += done;
    if (done < n) {
      if (pass == 0) run_floor(rec, g, done, unit);
      break;
    }
    measured += seconds_since(ts);
    units_done += double(n);
    unit_samples += double(n) * double(s);
    cost.per_sample = std::max((measured - cost.setup * units_done) / unit_samples,
                               kMinPerSampleShare * measured / unit_samples);
  }
  return rec;
}

}  // namespace ellipsis
