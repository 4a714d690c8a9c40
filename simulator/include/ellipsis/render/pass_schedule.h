// The passes of a render and their work units (docs/rendering.md, "Time budgets").
//
// A pass gives every block of pairs (render/estimator.h) s samples; a unit is one block's share
// of one pass. Within a pass the threads claim the blocks in order from one counter and a
// claimed unit is always finished, so the units done are a prefix; passes run one after the
// other. The render is a function of the seed and its PassRecord (the pass sizes and the units
// done) alone, never of the thread count or of when a budget ran out: scene_info records both,
// and PassLimits::replay renders them again bit for bit.
//
// Without a budget: one pass of render.samples. With a budget B, the passes are fitted to it,
// because every pass repeats each pair's setup (on the bunny a 1-sample pass costs about five
// samples): a pilot first times a spread subset of the pairs at 1 and kPilotSamples samples,
// which gives the cost of a pass as setup + s x per_sample, and pass 0 gets the most samples
// predicted to end by kFill x B. A further pass is fitted to what is left (with the per-sample
// cost pass 0 measured) while at least one sample fits. Each pass stops claiming at B; blocks
// that pass 0 did not reach then get one sample each (the floor of any budget: every pair is
// estimated), so a render ends within one unit of B plus, when the pilot was far off, that
// floor for the blocks left. render.samples does not limit a budgeted render.
//
// Each block is normalised by its own sample total, so every pair's estimate is the
// sample-weighted mean of independent, unbiased pass estimates: unbiased.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace ellipsis {

// What a render did: reproduces it. Units count the full-size units in order, pass after pass.
struct PassRecord {
  std::size_t blocks = 0;
  std::vector<long long> samples;  // per pass: samples per pair (ellipsoidal: per pair and bin)
  std::uint64_t units = 0;
  // Passes every block finished.
  std::uint64_t complete_passes() const { return blocks ? units / blocks : 0; }
  // Samples block b holds: the passes it finished; a block pass 0 did not reach holds the floor,
  // one sample.
  long long block_samples(std::size_t b) const;
  // The fewest samples any block holds (what every pair has at least).
  long long min_samples() const;
};

// Predicted seconds of one whole pass of s samples: setup + s x per_sample.
struct PassCost {
  double setup = 0.0, per_sample = 0.0;
  double seconds(long long s) const { return setup + double(s) * per_sample; }
};

// Samples of the pilot's second timing (its first is 1 sample), and the share of the time left
// a fitted pass is planned to fill (the rest absorbs the prediction's error).
inline constexpr long long kPilotSamples = 8;
inline constexpr double kFill = 0.95;

// The most samples (>= 0) whose pass is predicted to end within kFill x seconds_left.
long long fit_pass(const PassCost& cost, double seconds_left);
// The pass cost from the pilot's timings t1 (1 sample) and t8 (kPilotSamples), whole-pass seconds.
PassCost pilot_cost(double t1, double t8);

struct PassLimits {
  double budget_seconds = 0.0;     // > 0: fitted passes within this
  long long samples = 1;           // without a budget: one pass of this
  const PassRecord* replay = nullptr;  // exactly these passes and units (budget ignored)
};

// Runs the passes on the threads as described above and returns what it did. `probe(s)` runs the
// pilot at s samples and returns its seconds scaled to a whole pass (called only with a budget);
// `unit(pass, block, s)` renders one unit.
PassRecord run_passes(std::size_t blocks, const PassLimits& limits,
                      const std::function<double(long long samples)>& probe,
                      const std::function<void(std::uint64_t pass, std::size_t block,
                                               long long samples)>& unit);

}  // namespace ellipsis
