// ellipsis bench CONFIG.yaml [-o DIR] [--set key.path=value]... [--threads N]
//                [--cache-dir DIR | --no-cache] [--quiet]
// Speed against error (bench/speed_bench.h): every estimator over a ladder of budgets against a
// cached converged reference; writes DIR/results.csv, DIR/speed_vs_error.png, DIR/summary.md.
#include <fmt/format.h>

#include <memory>

#include "command.h"
#include "ellipsis/bench/speed_bench.h"

namespace ellipsis::app {
namespace {

struct BenchArgs {
  std::string config;
  std::string output;
  std::vector<std::string> overrides;
  std::string cache_dir;
  bool no_cache = false;
  int threads = 0;
  bool quiet = false;
};

int run_bench(const BenchArgs& a) {
  const BenchConfig config = load_bench_config(a.config, a.overrides);
  const std::filesystem::path dir =
      a.output.empty() ? std::filesystem::current_path() / "out" / "bench" / config.name
                       : std::filesystem::absolute(a.output);
  BenchOptions options;
  options.threads = a.threads;
  if (a.no_cache)
    options.cache_dir = std::filesystem::path();
  else if (!a.cache_dir.empty())
    options.cache_dir = std::filesystem::absolute(a.cache_dir);
  // One line per rung: a bench runs for minutes, and these lines are its progress (terminal only,
  // as for every command; the closing summary line is always printed).
  if (progress_allowed(a.quiet))
    options.log = [](const std::string& s) { fmt::print(stderr, "bench: {}\n", s); };

  const BenchReport report = run_speed_bench(config, options);
  const auto written = write_bench_outputs(report, dir);

  std::string line;
  for (const auto& l : config.bench.ladders) {
    const auto t = time_to_error(report.runs, l.method, 0.01);
    line += fmt::format("{}{} to 1 %: {}", line.empty() ? "" : "; ", l.method,
                        t ? fmt::format("{:.3g} s", *t) : "not reached");
  }
  fmt::print(stderr, "ellipsis bench: {} rungs, {} threads, {:.1f} s; {} -> {}\n",
             report.runs.size(), report.threads, report.total_seconds, line, dir.string());
  for (const auto& p : written) fmt::print("{}\n", p.string());
  return 0;
}

const CommandRegistrar registrar{
    "bench", "Speed against error: every estimator over a ladder of budgets vs a reference", 50,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<BenchArgs>();
      sub.add_option("config", args->config, "scene config (YAML) with an optional bench: section")
          ->required()
          ->check(CLI::ExistingFile);
      sub.add_option("-o,--output", args->output,
                     "output directory (default out/bench/<config name>)");
      sub.add_option("--set", args->overrides, "override a config key: key.path=value (YAML value)")
          ->allow_extra_args(false);
      sub.add_option("--threads", args->threads, "worker threads (0 = all)")
          ->check(CLI::NonNegativeNumber);
      auto* cache = sub.add_option("--cache-dir", args->cache_dir,
                                   "reference cache (default $ELLIPSIS_BENCH_CACHE, else "
                                   "$XDG_CACHE_HOME/ellipsis/bench_ref, else "
                                   "~/.cache/ellipsis/bench_ref)");
      sub.add_flag("--no-cache", args->no_cache, "render the reference anew and do not store it")
          ->excludes(cache);
      sub.add_flag("--quiet", args->quiet,
                   "no per-rung progress lines (the one-line summary remains)");
      return [args] { return run_bench(*args); };
    }};

}  // namespace
}  // namespace ellipsis::app
