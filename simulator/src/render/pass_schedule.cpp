// Progressive passes and work units (pass_schedule.h): the growing pass sizes and the in-order
// claiming of units by the threads.
#include "ellipsis/render/pass_schedule.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "ellipsis/core/parallel.h"

namespace ellipsis {

namespace {

// Largest growth of a pass over the one before, and the share of the blocks it is scaled by:
// one block's unit of pass p is about g / B of the passes before it (pass_schedule.h).
constexpr double kMaxGrowth = 1.0;
constexpr double kUnitShare = 0.05;
// Pass sizes stop growing here at the latest (far beyond any budget).
constexpr long long kSampleCeiling = 1ll << 50;

}  // namespace

PassSchedule::PassSchedule(long long max_samples, std::size_t blocks, bool budgeted)
    : m_blocks(std::max<std::size_t>(blocks, 1)),
      m_budgeted(budgeted),
      m_cap(std::clamp(max_samples, 1ll, kSampleCeiling)) {
  if (!budgeted) return;
  const double g = std::min(kMaxGrowth, kUnitShare * double(m_blocks));
  long long s = 1;
  for (;;) {
    m_growth.push_back(s);
    if (s >= m_cap) break;
    s = std::min(m_cap, std::max(s + 1, (long long)std::ceil(double(s) * (1.0 + g))));
  }
  m_prefix.resize(m_growth.size() + 1, 0);
  for (std::size_t p = 0; p < m_growth.size(); ++p) m_prefix[p + 1] = m_prefix[p] + m_growth[p];
}

long long PassSchedule::samples(std::uint64_t pass) const {
  if (!m_budgeted) return m_cap;
  return pass < m_growth.size() ? m_growth[pass] : m_cap;
}

long long PassSchedule::total(std::uint64_t passes) const {
  if (!m_budgeted) return (long long)passes * m_cap;
  const std::uint64_t n = m_growth.size();
  if (passes <= n) return m_prefix[passes];
  return m_prefix[n] + (long long)(passes - n) * m_cap;
}

std::uint64_t run_units(const PassSchedule& schedule, const UnitLimits& limits,
                        const std::function<void(std::uint64_t, std::size_t)>& unit) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const std::size_t blocks = schedule.blocks();
  const bool timed = limits.budget_seconds > 0.0;
  // Without a budget or a unit limit: one pass.
  const std::uint64_t max_units =
      limits.max_units > 0 ? limits.max_units
                           : (timed ? ~std::uint64_t(0) : std::uint64_t(blocks));
  const std::uint64_t first_pass = std::min<std::uint64_t>(blocks, max_units);
  std::atomic<std::uint64_t> next{0};
  std::atomic<bool> stop{false};
  // Per block: the passes done, so that its units run one after the other in pass order (the
  // film rows are summed in that order whatever thread runs them: bit-for-bit reproducible).
  std::unique_ptr<std::atomic<std::uint64_t>[]> done(new std::atomic<std::uint64_t>[blocks]);
  for (std::size_t b = 0; b < blocks; ++b) done[b].store(0, std::memory_order_relaxed);
  auto over = [&] {
    return std::chrono::duration<double>(Clock::now() - t0).count() >= limits.budget_seconds;
  };
  auto worker = [&](std::size_t) {
    for (;;) {
      // Checked before claiming; a claimed unit is always done, so the units done are a prefix.
      if (timed && next.load(std::memory_order_relaxed) >= first_pass &&
          (stop.load(std::memory_order_relaxed) || over())) {
        stop.store(true, std::memory_order_relaxed);
        return;
      }
      const std::uint64_t u = next.fetch_add(1, std::memory_order_relaxed);
      if (u >= max_units) return;
      const std::uint64_t pass = u / blocks;
      const std::size_t b = std::size_t(u % blocks);
      while (done[b].load(std::memory_order_acquire) != pass) std::this_thread::yield();
      unit(pass, b);
      done[b].store(pass + 1, std::memory_order_release);
    }
  };
  const int workers = std::max(1, tbb::this_task_arena::max_concurrency());
  parallel_for(std::size_t(workers), worker);
  return std::min(next.load(), max_units);
}

}  // namespace ellipsis
