// Progressive passes and the work units of a render (docs/rendering.md, "Time budgets").
//
// A render is a sequence of work units u = 0, 1, 2, ...: unit u is pass u / B of block u % B
// (B blocks of pairs, render/estimator.h), so passes are laid out one after the other. Threads
// claim units in that order from one counter, and a claimed unit is always finished, so the
// units done are exactly the first N: the render depends on the seed and N only, never on the
// thread count or on when the budget ran out. A time budget stops the claiming; it is checked
// before every unit, so a render ends at most one unit after its budget.
//
// Unit sizes stay small against the time already spent: without a budget the one pass has
// render.samples samples; with one, pass 0 has 1 sample (it always completes: one pass of
// every pair's setup is the floor of any budget) and pass p has
//     s_p = min(render.samples, max(s_{p-1} + 1, ceil(s_{p-1} (1 + g)))),  g = min(1, 0.05 B),
// so one block's unit takes about g / B <= 5 % of the passes before it: the overrun stays below
// about 5 % of the budget whatever render.samples is. Each block is normalised by its own
// sample total (blocks of the last, partial pass have one pass more), so every pair's estimate
// is the mean of its independent, unbiased pass estimates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace ellipsis {

class PassSchedule {
 public:
  // `max_samples` (render.samples) per pass without a budget; with one, the growing schedule.
  PassSchedule(long long max_samples, std::size_t blocks, bool budgeted);

  // Samples per pair (pathtrace) or per pair and bin (ellipsoidal) of pass p.
  long long samples(std::uint64_t pass) const;
  // Samples of passes [0, passes).
  long long total(std::uint64_t passes) const;
  // Complete passes of block b after the first `units` units.
  std::uint64_t passes_of_block(std::uint64_t units, std::size_t b) const {
    return units / m_blocks + (b < units % m_blocks ? 1 : 0);
  }
  std::size_t blocks() const { return m_blocks; }
  bool budgeted() const { return m_budgeted; }

 private:
  std::size_t m_blocks;
  bool m_budgeted;
  long long m_cap;
  std::vector<long long> m_growth, m_prefix;  // s_p while it grows, and prefix sums
};

struct UnitLimits {
  double budget_seconds = 0.0;  // > 0: stop claiming once spent (the first pass always completes)
  std::uint64_t max_units = 0;  // > 0: stop after exactly this many units
};

// Runs unit(pass, block) for u = 0, 1, ... on the threads as described above; units of one
// block run in pass order, never two at once (they add to the same film rows). Without a
// budget and a unit limit it runs one pass. Returns N, the number of units done.
std::uint64_t run_units(const PassSchedule& schedule, const UnitLimits& limits,
                        const std::function<void(std::uint64_t pass, std::size_t block)>& unit);

}  // namespace ellipsis
