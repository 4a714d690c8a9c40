// The bench ladder: the reference first (cached), then every rung of every method, `repeats`
// independent seeds each, in rounds (every rung once, then again). A rung's time is the renderer's
// own `seconds_render` (wall time of the estimator passes; the scene build is reported apart, as it
// is paid once per scene whatever the budget). Run seeds are 1 + repeat + 1000 * rung, disjoint
// from the reference's; each method's ladder starts with one untimed warm-up render.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <thread>
#include <utility>
#include <vector>

#include "ellipsis/bench/speed_bench.h"
#include "ellipsis/render/renderer.h"

#include "ellipsis/core/memory_budget.h"

namespace ellipsis {

namespace {

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}

struct Rung {
  BudgetKind kind;
  double budget;
};

// A rung's repeats so far, summed (finish_rung takes their means).
struct RungSums {
  BenchRun run;
  double e2 = 0;
  std::vector<double> order_e2;
};

RungSums start_rung(const BenchConfig& config, const BenchLadder& ladder, const Rung& rung,
                    const BenchReference& ref) {
  RungSums sums;
  sums.run.method = ladder.method;
  sums.run.kind = rung.kind;
  sums.run.budget = rung.budget;
  sums.run.repeats = config.bench.repeats;
  sums.order_e2.assign(ref.order_H.size(), 0.0);
  return sums;
}

// Repeat r of a rung (seed 1 + r + 1000 x rung_index), added to its sums.
void run_repeat(const BenchConfig& config, const BenchLadder& ladder, const Rung& rung,
                int rung_index, int r, const BenchReference& ref, const BenchOptions& options,
                RungSums* sums) {
  RenderConfig c = config.render;
  c.render.method = ladder.method;
  if (rung.kind == BudgetKind::Samples) {
    c.render.samples = (long long)rung.budget;
    c.render.time_budget = 0;
  } else {
    c.render.time_budget = rung.budget;  // fitted passes: render.samples does not limit it
  }
  c.render.seed = 1 + (unsigned long long)r + 1000ULL * (unsigned long long)rung_index;
  c.ground_truth.enabled = false;
  c.output.previews = false;
  RenderOptions opt;
  opt.threads = options.threads;
  const RenderResult res = render(c, opt);
  const ErrorMetrics m = compare_to_reference(res.capture.H, ref.H);
  BenchRun& run = sums->run;
  sums->e2 += m.rel_l2 * m.rel_l2;
  // Every recorded order against its own reference (an order with no signal, e.g. where
  // nothing interreflects, has no relative error: left at 0).
  for (std::size_t o = 0; o < sums->order_e2.size() && o < res.order_H.size(); ++o) {
    bool any = false;
    for (float v : ref.order_H[o]) any |= v != 0.0f;
    if (!any) continue;
    const double e = compare_to_reference(res.order_H[o], ref.order_H[o]).rel_l2;
    sums->order_e2[o] += e * e;
  }
  run.max_bin += m.max_bin;
  run.p999_bin += m.p999_bin;
  run.rel_sum += m.rel_sum;
  run.seconds += res.stats.seconds_render;
  run.seconds_scene += res.stats.seconds_scene;
  run.cpu_seconds += res.stats.cpu_seconds_render;
  run.samples = res.stats.samples_per_point;  // the same for every repeat of a sample rung
  run.threads = res.stats.threads;
  run.triangles = res.stats.triangles;
}

// The means over the repeats, and the errors less the reference's own.
BenchRun finish_rung(RungSums sums, const BenchReference& ref) {
  BenchRun run = std::move(sums.run);
  const double n = double(run.repeats);
  run.rel_l2 = std::sqrt(sums.e2 / n);
  run.rel_l2_corrected =
      std::sqrt(std::max(0.0, run.rel_l2 * run.rel_l2 - ref.rel_l2_error * ref.rel_l2_error));
  for (std::size_t o = 0; o < sums.order_e2.size(); ++o) {
    const double e = std::sqrt(sums.order_e2[o] / n), er = ref.order_rel_l2_error[o];
    run.order_rel_l2.push_back(e);
    run.order_rel_l2_corrected.push_back(std::sqrt(std::max(0.0, e * e - er * er)));
  }
  run.max_bin /= n;
  run.p999_bin /= n;
  run.rel_sum /= n;
  run.seconds /= n;
  run.seconds_scene /= n;
  run.cpu_seconds /= n;
  return run;
}

}  // namespace

MachineInfo current_machine() {
  MachineInfo m;
  m.hardware_threads = std::thread::hardware_concurrency();
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) m.cpu_model = trim(line.substr(colon + 1));
      break;
    }
  }
  if (m.cpu_model.empty()) m.cpu_model = "unknown";
  std::ifstream load("/proc/loadavg");
  std::getline(load, m.load_average);
  m.load_average = trim(m.load_average);
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  m.date_utc = buf;
  return m;
}

BenchReport run_speed_bench(const BenchConfig& config, const BenchOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const BenchSettings& s = config.bench;
  BenchReport report;
  report.name = config.name;
  report.config_yaml = to_yaml(config.render);
  report.scan_points = config.render.capture.grid[0] * config.render.capture.grid[1];
  report.bins = config.render.time.bins;

  // Sized before the first render: the reference's two halves are held together, then the
  // reference beside each rung's capture (the renderer sizes its own buffers on top).
  {
    const auto& g = config.render.capture.grid;
    const std::uint64_t capture_bytes = buffer_bytes(
        {std::uint64_t(g[0]), std::uint64_t(g[1]), std::uint64_t(config.render.time.bins)},
        sizeof(float));
    MemoryEstimate need;
    need.add("reference half A (H)", capture_bytes).add("reference half B (H)", capture_bytes);
    require_memory(need, fmt::format("bench '{}'", config.name),
                   "lower capture.grid or time.bins in the bench config");
  }
  const std::filesystem::path cache = options.cache_dir      ? *options.cache_dir
                                      : !s.cache_dir.empty() ? s.cache_dir
                                                             : default_reference_cache_dir();
  report.reference = get_reference(config.render, s.reference_method, s.reference_samples, cache,
                                   options.threads, options.log);

  for (const BenchLadder& ladder : s.ladders) {
    std::vector<Rung> rungs;
    for (long long n : ladder.samples) rungs.push_back({BudgetKind::Samples, double(n)});
    for (double t : ladder.time_budgets) rungs.push_back({BudgetKind::Seconds, t});
    // One untimed render of the first rung: the first render of a process pays for the thread
    // pool's start and cold caches, which would otherwise land on the coarsest rung.
    if (!rungs.empty()) {
      RungSums warm_up = start_rung(config, ladder, rungs.front(), report.reference);
      run_repeat(config, ladder, rungs.front(), 999, 0, report.reference, options, &warm_up);
    }
    // The repeats in rounds, every rung once a round: a machine whose speed drifts over minutes
    // slows every rung alike instead of the rungs that happened to run then (the sample rungs
    // and the time budgets they are compared with, above all).
    std::vector<RungSums> sums;
    for (const Rung& rung : rungs)
      sums.push_back(start_rung(config, ladder, rung, report.reference));
    for (int r = 0; r < s.repeats; ++r) {
      for (std::size_t i = 0; i < rungs.size(); ++i)
        run_repeat(config, ladder, rungs[i], int(i), r, report.reference, options, &sums[i]);
      if (options.log && s.repeats > 1)
        options.log(fmt::format("{:<11} round {} of {} done", ladder.method, r + 1, s.repeats));
    }
    for (std::size_t i = 0; i < rungs.size(); ++i) {
      const BenchRun run = finish_rung(std::move(sums[i]), report.reference);
      report.threads = run.threads;
      if (options.log) {
        std::string orders;
        for (std::size_t o = 0; o < run.order_rel_l2.size(); ++o)
          orders += fmt::format(", order {} {:.3e}", report.reference.first_order + int(o),
                                run.order_rel_l2[o]);
        options.log(
            fmt::format("{:<11} {} {:>8g}: {:8.3f} s, {:>7} samples, rel L2 {:.3e}, "
                        "max bin {:.3e}, p99.9 bin {:.3e}{}",
                        run.method, to_string(run.kind), run.budget, run.seconds, run.samples,
                        run.rel_l2, run.max_bin, run.p999_bin, orders));
      }
      report.runs.push_back(run);
    }
  }
  report.reference.H.clear();
  report.reference.H.shrink_to_fit();
  for (auto& h : report.reference.order_H) std::vector<float>().swap(h);
  report.machine = current_machine();
  report.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace ellipsis
