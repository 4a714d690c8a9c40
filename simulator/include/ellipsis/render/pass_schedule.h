// The passes of a render and their work units (docs/rendering.md, "Time budgets").
//
// A pass gives every block of pairs (render/estimator.h) samples; a unit is one block's share of
// one pass. A pass is cut into K segments (PassLayout: kSegments, or one per block when there are
// fewer; a block's segment is a Fibonacci hash of its index, so that each segment is spread over
// the whole scan, rows and columns alike), visited in the order segment 0's blocks, segment 1's,
// ...; every segment has its own sample count. Within a segment the threads claim blocks in order
// from one counter and a claimed unit is always finished, so the units done are a prefix of that
// visiting order, pass after pass. The render is a function of the seed and its PassRecord (the
// segments' sample counts and the units done) alone, never of the thread count or of when a
// budget ran out: scene_info records both, and PassLimits::replay renders them again bit for
// bit.
//
// Without a budget: one pass of render.samples in every segment. With a budget B the segments
// are fitted to it, because every pass repeats each pair's setup (on the bunny a 1-sample pass
// costs about five more samples), so B is best spent in one pass: a pilot first times a spread
// subset of the blocks at 1 and at more samples (the smaller of two runs at each), which gives
// a block's cost as setup + s x per_sample; each segment then gets the samples predicted to let the
// rest of the pass end within kFill of the time left, rounded to the nearest whole sample, with the
// per-sample cost that the segments done measured (and the setup no larger than their time per
// unit less the pilot's measured slope times their samples: a pilot timing that caught a stall,
// or a 1-sample timing long in both runs, is not believed). So the first segment is planned
// by the pilot and the later ones correct it. Time left after pass 0 goes to a further pass fitted
// the same way, while at least one sample fits. Claiming stops at B, in pass 0 at B (1 +
// kDeadlineGrace); blocks that pass 0 did not reach then get one sample each (the floor of any
// budget: every pair is estimated), so a render ends within one unit of B (1 + kDeadlineGrace)
// plus, when the plan was far off, that floor for the blocks left.
// render.samples does not limit a budget.
//
// Each block is normalised by its own sample total, so every pair's estimate is the
// sample-weighted mean of independent, unbiased pass estimates: unbiased.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace ellipsis {

// Segments a pass is cut into, at most (a power of two, for the hash): the first, planned by the
// pilot alone, is 1/16 of the pass, and the threads' wait at each segment's end (at most a unit
// each) stays negligible.
inline constexpr std::size_t kSegments = 16;

// Which blocks each segment holds, and the order a pass visits them in.
class PassLayout {
 public:
  explicit PassLayout(std::size_t blocks);
  std::size_t blocks() const { return m_position.size(); }
  std::size_t segments() const { return m_start.size() - 1; }
  // Segment g's blocks are order()[start(g) .. start(g + 1)), in increasing index.
  std::size_t start(std::size_t g) const { return m_start[g]; }
  std::size_t count(std::size_t g) const { return m_start[g + 1] - m_start[g]; }
  const std::vector<std::size_t>& order() const { return m_order; }
  std::size_t position(std::size_t b) const { return m_position[b]; }  // in order()
  std::size_t segment(std::size_t b) const;

 private:
  std::vector<std::size_t> m_order, m_position, m_start;
};

// What a render did: reproduces it.
struct PassRecord {
  std::size_t blocks = 0;
  // Per segment, pass after pass (K per pass; the last pass may stop early): samples per pair
  // (ellipsoidal: per pair and bin).
  std::vector<long long> samples;
  std::uint64_t units = 0;  // units done, in visiting order, pass after pass

  std::uint64_t complete_passes() const { return blocks ? units / blocks : 0; }
  // Samples each block holds: its segment's count in every pass it finished; a block pass 0 did
  // not reach holds the floor, one sample.
  std::vector<long long> block_samples() const;
  long long min_samples() const;  // what every pair holds at least
};

// Predicted seconds of one block's unit of s samples (the threads' share: a whole pass of n
// blocks takes n x this): setup + s x per_sample.
struct UnitCost {
  double setup = 0.0, per_sample = 0.0;
  double seconds(long long s) const { return setup + double(s) * per_sample; }
};

// Samples of the pilot's second timing (its first is 1 sample; it grows 8-fold while the plan
// has 8 x more, within kPilotShare of the budget: path tracing's samples are cheap), and the
// share of the time left a fitted pass is planned to fill (the rest absorbs the prediction's
// error).
inline constexpr long long kPilotSamples = 8;
// Runs of the pilot at each sample count; its timing is their smallest (run_pilot).
inline constexpr int kPilotRuns = 2;
inline constexpr double kPilotShare = 0.05;
inline constexpr double kFill = 0.95;
// How far past the budget the first pass's segments may still claim units (a share of the
// budget). A segment planned to end within kFill of the time left can still run late when the
// machine slows (this project's 2-core VM changes speed by up to 1.5x within minutes), and a
// segment cut at the budget leaves its unreached blocks at the one-sample floor: on the bunny,
// where a segment is 1/16 of the pairs, a 10.6 s budget cut in its last segment had 1.13x the
// error of one pass of its length. Claiming on for 3 % more turns most such cuts into an overrun
// of a fraction of one segment; a pass further off its plan still ends at the floor, within
// B + 10 %.
inline constexpr double kDeadlineGrace = 0.03;

// The most samples (>= 0) for which `units` more units are predicted to end within kFill x
// seconds_left.
long long fit_units(const UnitCost& cost, std::size_t units, double seconds_left);
// The whole number of samples nearest to the fit for `units` more units within kFill x
// seconds_left (>= 0). Each segment rounds its fit to the nearest: a segment that took half a
// sample less leaves that time to the next fit, so a pass's segments stay within a sample of one
// another (the most that fits, fit_units, left every segment up to a sample short and the last
// ones made up for all of them: 4 samples growing to 7 on a 2 s bunny budget).
long long nearest_units(const UnitCost& cost, std::size_t units, double seconds_left);
// A unit's cost from the pilot's timings of a whole pass of `blocks` blocks: t1 at 1 sample,
// ts at s > 1 samples.
UnitCost pilot_cost(double t1, double ts, long long s, std::size_t blocks);

struct PassLimits {
  double budget_seconds = 0.0;         // > 0: fitted passes within this
  long long samples = 1;               // without a budget: one pass of this
  const PassRecord* replay = nullptr;  // exactly these segments and units (budget ignored)
  // In and out, with a budget: a unit's cost measured before (the renders of an exhaustive
  // capture's laser spots cost alike: the pilot runs for the first only), then this render's.
  UnitCost* model = nullptr;
};

// Runs the passes on the threads as described above and returns what it did. `probe(s)` runs the
// pilot at s samples and returns its seconds scaled to a whole pass (called only with a budget);
// `unit(pass, block, s)` renders one unit.
PassRecord run_passes(
    std::size_t blocks, const PassLimits& limits,
    const std::function<double(long long samples)>& probe,
    const std::function<void(std::uint64_t pass, std::size_t block, long long samples)>& unit);

}  // namespace ellipsis
