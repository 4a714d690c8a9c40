// Passes and work units (pass_schedule.h): the pass record, the fitted segment sizes and the
// in-order claiming of a segment's units by the threads.
#include "ellipsis/render/pass_schedule.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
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

// Positions [begin, end) of a pass's visiting order (layout.order()) of pass `pass` at s
// samples, claimed in order by the threads. With a deadline the claiming stops once it is
// reached; a claimed unit is always finished, so the positions done are [begin, returned).
std::size_t run_positions(const PassLayout& layout, std::size_t begin, std::size_t end,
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
      unit(pass, layout.order()[j], s);
    }
  };
  const int workers = std::max(1, tbb::this_task_arena::max_concurrency());
  parallel_for(std::size_t(workers), worker);
  return std::min(next.load(), end);
}

// The floor: one sample for every block of pass 0 from visiting position `from` on.
void run_floor(const PassLayout& layout, std::size_t from, const Unit& unit) {
  run_positions(layout, from, layout.blocks(), 0, 1, nullptr, unit);
}

PassRecord replay(const PassLayout& layout, const PassRecord& want, const Unit& unit) {
  const std::size_t blocks = layout.blocks(), k = layout.segments();
  PassRecord done{blocks, {}, 0};
  for (std::size_t i = 0; i < want.samples.size() && done.units < want.units; ++i) {
    const std::size_t g = i % k;
    const std::uint64_t pass = i / k;
    const std::size_t n =
        std::size_t(std::min<std::uint64_t>(layout.count(g), want.units - done.units));
    done.samples.push_back(want.samples[i]);
    done.units += run_positions(layout, layout.start(g), layout.start(g) + n, pass, want.samples[i],
                                nullptr, unit) -
                  layout.start(g);
  }
  if (done.units < blocks) run_floor(layout, std::size_t(done.units), unit);
  return done;
}

}  // namespace

PassLayout::PassLayout(std::size_t blocks) : m_position(blocks) {
  const std::size_t k = std::min(kSegments, std::max<std::size_t>(blocks, 1));
  m_start.assign(k + 1, 0);
  std::vector<std::size_t> seg(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    seg[b] = blocks <= kSegments ? b : segment(b);
    ++m_start[seg[b] + 1];
  }
  for (std::size_t g = 0; g < k; ++g) m_start[g + 1] += m_start[g];
  std::vector<std::size_t> fill(m_start.begin(), m_start.end() - 1);
  m_order.resize(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    m_position[b] = fill[seg[b]]++;
    m_order[m_position[b]] = b;
  }
}

std::size_t PassLayout::segment(std::size_t b) const {
  static_assert((kSegments & (kSegments - 1)) == 0, "kSegments must be a power of two");
  if (blocks() <= kSegments) return b;
  // Fibonacci hashing: the top bits of b x 2^32 / golden ratio, well spread for any stride.
  constexpr int kBits = std::countr_zero(kSegments);
  return std::size_t((std::uint32_t(b) * 2654435769u) >> (32 - kBits));
}

std::vector<long long> PassRecord::block_samples() const {
  std::vector<long long> out(blocks, 0);
  if (blocks == 0) return out;
  const PassLayout layout(blocks);
  const std::size_t k = layout.segments();
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t g = layout.segment(b), pos = layout.position(b);
    if (units < blocks) {
      out[b] = pos < units && g < samples.size() ? samples[g] : 1;
      continue;
    }
    const std::uint64_t passes = units / blocks + (pos < units % blocks ? 1 : 0);
    for (std::uint64_t p = 0; p < passes && p * k + g < samples.size(); ++p)
      out[b] += samples[p * k + g];
  }
  return out;
}

long long PassRecord::min_samples() const {
  const std::vector<long long> s = block_samples();
  return s.empty() ? 0 : *std::min_element(s.begin(), s.end());
}

namespace {

// The samples (real, <= 0 when not even the setup fits) for which `units` more units end within
// kFill x seconds_left: fit_units takes the whole part, nearest_units the nearest whole number.
double fitted_samples(const UnitCost& cost, std::size_t units, double seconds_left) {
  if (units == 0 || !(cost.per_sample > 0.0)) return 0.0;
  return (kFill * seconds_left / double(units) - cost.setup) / cost.per_sample;
}

long long whole_samples(double samples) {
  return samples > 0.0 ? (long long)std::min(samples, double(kSampleCeiling)) : 0;
}

}  // namespace

long long fit_units(const UnitCost& cost, std::size_t units, double seconds_left) {
  return whole_samples(std::floor(fitted_samples(cost, units, seconds_left)));
}

long long nearest_units(const UnitCost& cost, std::size_t units, double seconds_left) {
  return whole_samples(std::floor(fitted_samples(cost, units, seconds_left) + 0.5));
}

namespace {

// The per-sample seconds of a whole pass from the pilot's timings (t1 at 1 sample, ts at s > 1):
// their difference over the samples between them, or the floor kMinPerSampleShare x ts's mean
// where that is larger (*measured false: the timings then measured no slope).
double pilot_slope(double t1, double ts, long long s, bool* measured) {
  const double k = double(std::max(s, 2ll));
  const double difference = (ts - t1) / (k - 1.0);
  const double floor = kMinPerSampleShare * std::max(ts, 1e-12) / k;
  *measured = difference > floor;
  return std::max(difference, floor);
}

}  // namespace

UnitCost pilot_cost(double t1, double ts, long long s, std::size_t blocks) {
  const double n = double(std::max<std::size_t>(blocks, 1));
  bool measured = false;
  UnitCost c;
  c.per_sample = pilot_slope(t1, ts, s, &measured) / n;
  c.setup = std::max(0.0, t1 / n - c.per_sample);
  return c;
}

namespace {

// The pilot (pass_schedule.h): at 1 sample twice (the first run also touches the threads'
// buffers), then at kPilotSamples twice, 8 x more while the pass it plans would still have 8 x
// the pilot's samples and the next two timings (at most 8 x the last each) stay within
// kPilotShare of the budget: the cost per sample falls with the samples (they reuse what a pair
// set up), so the pilot times near the plan's own count where that is cheap. Each count's timing
// is the smaller of its two runs (kPilotRuns): the pilot's runs take milliseconds, and a stall
// only lengthens one (one bunny render in 15 at a 1 s budget planned 1, 1, 1, 1, 1, 2, ...
// samples where the others planned 2 or 3 throughout; none in 30 with two runs). A 1-sample
// timing long in both runs is what setup_bound corrects.
// `slope`: the per-sample cost the timings measured (for setup_bound), 0 where their difference
// was below the floor pilot_cost puts under it (the slope is then not a measurement).
UnitCost run_pilot(const std::function<double(long long)>& probe, std::size_t blocks, double budget,
                   double* slope) {
  const auto t0 = Clock::now();
  const auto timing = [&probe](long long s) {
    double best = probe(s);
    for (int run = 1; run < kPilotRuns; ++run) best = std::min(best, probe(s));
    return best;
  };
  const double t1 = timing(1);
  long long s = kPilotSamples;
  for (;;) {
    const auto ts_start = Clock::now();
    const double ts = timing(s);
    const UnitCost cost = pilot_cost(t1, ts, s, blocks);
    const double last = seconds_since(ts_start) / double(kPilotRuns);
    bool measured = false;
    pilot_slope(t1, ts, s, &measured);
    *slope = measured ? cost.per_sample : 0.0;
    const long long plan = fit_units(cost, blocks, budget - seconds_since(t0));
    if (plan < 8 * s || s >= kSampleCeiling / 8 ||
        seconds_since(t0) + double(kPilotRuns) * 8.0 * last > kPilotShare * budget)
      return cost;
    s *= 8;
  }
}

// The largest setup the segments done allow (per_unit: their seconds per unit, mean_samples:
// their samples per unit): what a unit took less the pilot's measured slope times its samples
// (slope 0 where the pilot measured none, or where the cost was carried from another render:
// what a unit took). The pilot's timings at 1 and at kPilotSamples samples fix its slope to
// within a seventh of a timing's error, but its setup takes the whole error of the 1-sample
// timing: one whose 1-sample timing was ~20 % long in both runs had a setup ~30 % too large,
// which the bound without the slope could not correct while the segments ran one sample each
// (the per-sample cost fitted to them under that setup fell to its floor, and a plan of 1.4
// samples rounded to 1 segment after segment; docs/bench.md). Only the setup is bounded: the
// segments' line still passes through their own timing, with a slope no smaller than the
// pilot's, so the slope the segments fit is never taken from the pilot alone (setting it to the
// pilot's was tried: on the 10^6-triangle bunny, whose per-sample cost falls with the samples
// and whose pilot slopes differ by 45 % between renders, the segments then swung between 11 and
// 16 samples and the last ran into the deadline).
double setup_bound(double slope, double per_unit, double mean_samples) {
  return std::max(0.0, per_unit - slope * mean_samples);
}

}  // namespace

PassRecord run_passes(std::size_t blocks, const PassLimits& limits,
                      const std::function<double(long long)>& probe, const Unit& unit) {
  const PassLayout layout(blocks);
  if (limits.replay) return replay(layout, *limits.replay, unit);
  PassRecord rec{blocks, {}, 0};
  if (blocks == 0) return rec;
  const std::size_t k = layout.segments();
  if (!(limits.budget_seconds > 0.0)) {
    const long long s = std::clamp(limits.samples, 1ll, kSampleCeiling);
    rec.samples.assign(k, s);
    rec.units = run_positions(layout, 0, blocks, 0, s, nullptr, unit);
    return rec;
  }
  const auto t0 = Clock::now();
  const auto at = [t0](double seconds) {
    return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  };
  // The first pass claims on until kDeadlineGrace past the budget (every pair's estimate rests
  // on it); the passes after it stop at the budget.
  const Clock::time_point deadline = at(limits.budget_seconds),
                          first_deadline = at(limits.budget_seconds * (1.0 + kDeadlineGrace));
  // The pilot's measured slope (setup_bound; 0 with a carried cost).
  double slope = 0.0;
  UnitCost cost = limits.model && limits.model->per_sample > 0.0
                      ? *limits.model
                      : run_pilot(probe, blocks, limits.budget_seconds, &slope);
  // What the segments done measured: seconds, units, and units x samples.
  double measured = 0.0, units_done = 0.0, unit_samples = 0.0;
  for (std::size_t i = 0;; ++i) {
    const std::size_t g = i % k;
    const std::uint64_t pass = i / k;
    const std::size_t n = layout.count(g), begin = layout.start(g);
    // Plan the rest of this pass (this segment and the ones after it) into the time left.
    const double left = limits.budget_seconds - seconds_since(t0);
    long long s = nearest_units(cost, blocks - begin, left);
    if (pass == 0) s = std::max(s, 1ll);
    if (s < 1) break;
    rec.samples.push_back(s);
    const auto ts = Clock::now();
    const std::size_t done = run_positions(layout, begin, begin + n, pass, s,
                                           pass == 0 ? &first_deadline : &deadline, unit) -
                             begin;
    rec.units += done;
    if (done < n) {
      if (pass == 0) run_floor(layout, begin + done, unit);
      break;
    }
    if (n == 0) continue;
    measured += seconds_since(ts);
    units_done += double(n);
    unit_samples += double(n) * double(s);
    cost.setup =
        std::min(cost.setup, setup_bound(slope, measured / units_done, unit_samples / units_done));
    cost.per_sample = std::max((measured - cost.setup * units_done) / unit_samples,
                               kMinPerSampleShare * measured / unit_samples);
  }
  if (limits.model) *limits.model = cost;
  return rec;
}

}  // namespace ellipsis
