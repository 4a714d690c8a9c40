// `ellipsis bench`: speed against error. Every estimator of a config's scene is rendered over a
// ladder of budgets (sample counts, coarse to fine, or time budgets), each run timed (the
// renderer's own wall seconds of its estimator passes) and compared with a converged reference
// of the same scene (relative L2 error over the whole transient H, and the worst relative error
// of the bins above 1 % of the peak). The reference is rendered once per scene with the
// lower-variance estimator at a high budget, as two independent halves whose difference
// estimates its own error, and cached on disk under a hash of the resolved config.
//
// The bench settings live in a `bench:` section of the scene config (speed_bench_config.cpp,
// where every key's default is written); the rest of the document is an ordinary render config.
// Outputs (speed_bench_report.cpp, speed_bench_plot.cpp): DIR/results.csv,
// DIR/speed_vs_error.png, DIR/summary.md.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ellipsis/scene/render_config.h"

namespace ellipsis {

// Estimators by their render.method names (render/estimator.h). Path tracing is the bench's
// baseline: the unbiased estimator every other one is compared against at equal time (first in
// the default method list, the denominator of every MSE ratio). The default reference is the
// estimator that converges fastest on the bench scenes.
inline const std::string kBaselineMethod = "pathtrace";
inline const std::string kDefaultReferenceMethod = "ellipsoidal";

enum class BudgetKind { Samples, Seconds };

struct BenchLadder {
  std::string method = kBaselineMethod;
  std::vector<long long> samples;    // render.samples per run, strictly increasing
  std::vector<double> time_budgets;  // render.time_budget per run (s), strictly increasing
};

struct BenchSettings {
  std::vector<BenchLadder> ladders;  // one per method, in the order they are listed
  std::string reference_method = kDefaultReferenceMethod;
  long long reference_samples = 0;  // total over both halves; 0 = 8 x that method's top rung
  int repeats = 1;                  // independent seeds per rung (errors are RMS over them)
  std::filesystem::path cache_dir;  // empty = default_reference_cache_dir()
};

struct BenchConfig {
  RenderConfig render;  // the scene (render.method/samples/seed/time_budget are set per run)
  BenchSettings bench;
  std::string name;  // the config's file stem, for titles
};

// Parses the `bench:` section (an absent section gives the defaults).
BenchSettings parse_bench_settings(const ConfigNode& bench);
// Loads a config file with a `bench:` section: applies the overrides, parses `bench` here and
// the rest with parse_render_config (which would reject the extra top-level key).
BenchConfig load_bench_config(const std::filesystem::path& path,
                              const std::vector<std::string>& overrides = {});

// ---- errors against a reference ----------------------------------------------------------

struct ErrorMetrics {
  double rel_l2 = 0;   // ||H - R||_2 / ||R||_2 over every (point, bin)
  double max_bin = 0;  // max |H - R| / R over the bins with R >= peak_fraction * max R
  // The 99.9th percentile (nearest rank) of |H - R| / R over the same bins: the fireflies'
  // measure that, unlike max_bin, a single unlucky bin of millions does not set.
  double p999_bin = 0;
  double rel_sum = 0;  // |sum H - sum R| / sum R: error of the steady-state total (bias check)
  std::size_t bins_judged = 0;  // bins that entered max_bin
};

// Throws RuntimeError when sizes differ or the reference is all zeros.
ErrorMetrics compare_to_reference(const std::vector<float>& h, const std::vector<float>& ref,
                                  double peak_fraction = 0.01);

// The q-quantile (0 < q <= 1) of `values` by nearest rank: the smallest v with at least
// ceil(q n) values <= v (0 for none). Reorders `values`.
double nearest_rank_quantile(std::vector<double>& values, double q);

// Relative L2 error of the mean (A + B) / 2 of two independent renders: ||A - B|| / 2 / ||mean||
// (the error of each has variance s^2 per bin, the mean's s^2 / 2, the difference's 2 s^2).
double half_difference_error(const std::vector<float>& a, const std::vector<float>& b);

// ---- the reference ---------------------------------------------------------------------

struct BenchReference {
  std::string method = kDefaultReferenceMethod;
  long long samples = 0;       // total over both halves
  double rel_l2_error = 0;     // its own estimated relative L2 error (half_difference_error)
  double seconds = 0;          // render seconds when it was computed
  std::string key;             // hex hash of the normalised config
  std::filesystem::path file;  // where it is cached (empty when caching is off)
  bool from_cache = false;
  std::vector<float> H;  // layout of Capture::H
  // With more than one recorded order (render.bounces, docs/path_orders.md): order
  // first_order + i in order_H[i], with its own estimated error; the bench judges every order.
  int first_order = 3;
  std::vector<std::vector<float>> order_H;
  std::vector<double> order_rel_l2_error;
};

// The resolved config with everything that does not change the expected transient normalised
// (seed, samples, time budget, output, ground truth, previews), plus the reference's method and
// budget, and the bytes of every mesh file: what the cache key hashes.
std::string reference_identity(const RenderConfig& render, const std::string& method, long long samples);
std::string hash_hex(const std::string& text);  // 64-bit FNV-1a, 16 hex digits

// $ELLIPSIS_BENCH_CACHE, else $XDG_CACHE_HOME/ellipsis/bench_ref, else ~/.cache/ellipsis/bench_ref.
std::filesystem::path default_reference_cache_dir();

using BenchLog = std::function<void(const std::string&)>;

// Loads the reference from `cache_dir` (when not empty) or renders and stores it there.
BenchReference get_reference(const RenderConfig& render, const std::string& method, long long samples,
                             const std::filesystem::path& cache_dir, int threads,
                             const BenchLog& log = {});

// ---- the ladder ------------------------------------------------------------------------

struct BenchRun {
  std::string method = kBaselineMethod;
  BudgetKind kind = BudgetKind::Samples;
  double budget = 0;         // samples, or seconds of time budget
  double seconds = 0;        // mean render seconds over repeats
  double seconds_scene = 0;  // mean scene-build seconds (not in `seconds`)
  double cpu_seconds = 0;    // mean process CPU seconds of the passes (RenderStats), all threads
  long long samples = 0;     // samples per point (pathtrace) or per point and bin (ellipsoidal)
  int repeats = 0;
  double rel_l2 = 0;            // RMS over repeats
  double rel_l2_corrected = 0;  // sqrt(max(0, rel_l2^2 - ref_err^2)): reference noise removed
  double max_bin = 0;           // mean over repeats
  double p999_bin = 0;          // mean over repeats
  double rel_sum = 0;           // mean over repeats
  int threads = 0;
  std::size_t triangles = 0;
  // Per recorded order (when the reference has them): relative L2 error of that order's
  // transient against the reference's, RMS over repeats, and with the reference noise removed.
  std::vector<double> order_rel_l2, order_rel_l2_corrected;
};

struct MachineInfo {
  unsigned hardware_threads = 0;
  std::string cpu_model;
  std::string load_average;  // /proc/loadavg at the end of the bench (other processes running)
  std::string date_utc;      // ISO 8601
};
MachineInfo current_machine();

struct BenchReport {
  std::string name;
  std::string config_yaml;  // to_yaml of the scene config
  int scan_points = 0, bins = 0;
  BenchReference reference;  // H cleared after the runs
  std::vector<BenchRun> runs;
  MachineInfo machine;
  int threads = 0;
  double total_seconds = 0;
};

struct BenchOptions {
  int threads = 0;                                 // 0 = all hardware threads
  std::optional<std::filesystem::path> cache_dir;  // overrides the config's; empty path = off
  BenchLog log;
};

BenchReport run_speed_bench(const BenchConfig& config, const BenchOptions& options = {});

// ---- summaries -------------------------------------------------------------------------

// Time at which the error of a method falls to `target`, interpolated linearly in log-log
// between the first two consecutive runs (sorted by seconds) that bracket it. nullopt if no
// run reaches it; the first run's time if the first run is already below.
std::optional<double> time_to_error(const std::vector<BenchRun>& runs, const std::string& method,
                                    double target);

// Least-squares power law log e = a + b log t over a method's runs; {a, b}.
std::pair<double, double> power_law_fit(const std::vector<BenchRun>& runs, const std::string& method);

// Error of a method at time t, interpolated in log-log between its runs; nullopt outside them.
std::optional<double> error_at_time(const std::vector<BenchRun>& runs, const std::string& method,
                                    double seconds);

// ---- outputs ---------------------------------------------------------------------------

void write_results_csv(const BenchReport& report, const std::filesystem::path& path);
void write_speed_plot(const BenchReport& report, const std::filesystem::path& path);
void write_summary_md(const BenchReport& report, const std::filesystem::path& path);
// All three into `dir`; returns their paths.
std::vector<std::filesystem::path> write_bench_outputs(const BenchReport& report,
                                                       const std::filesystem::path& dir);

const char* to_string(BudgetKind kind);

}  // namespace ellipsis
