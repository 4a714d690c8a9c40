// The bench's text outputs: results.csv (one row per rung) and summary.md (time to 1 %,
// equal-time MSE ratios, machine, reference). Both written atomically.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "ellipsis/core/error.h"
#include "ellipsis/io/atomic_file.h"
#include "ellipsis/bench/speed_bench.h"

namespace ellipsis {

namespace {

std::vector<std::string> methods_of(const BenchReport& r) {
  std::vector<std::string> out;
  for (const auto& run : r.runs)
    if (std::find(out.begin(), out.end(), run.method) == out.end()) out.push_back(run.method);
  return out;
}

std::string seconds_str(double s) {
  return s < 0.1   ? fmt::format("{:.3f} s", s)
         : s < 100 ? fmt::format("{:.2f} s", s)
                   : fmt::format("{:.0f} s", s);
}

// Equal-time comparison of `other` against `base` at the runs' times inside both ranges.
struct Matched {
  double t, e_base, e_other;
};
std::vector<Matched> matched_times(const BenchReport& r, const std::string& base, std::string other) {
  std::set<double> times;
  for (const auto& run : r.runs)
    if (run.method == base || run.method == other) times.insert(run.seconds);
  std::vector<Matched> out;
  for (double t : times) {
    const auto eb = error_at_time(r.runs, base, t), eo = error_at_time(r.runs, other, t);
    if (eb && eo && *eo > 0) out.push_back({t, *eb, *eo});
  }
  return out;
}

// A power-law fit is used to extrapolate only when it rests on >= 3 runs and its slope is that
// of a converging Monte Carlo estimator (a fixed per-render cost, e.g., flattens short ladders).
bool fit_is_sane(const std::vector<BenchRun>& runs, const std::string& m) {
  int n = 0;
  for (const auto& r : runs) n += r.method == m && r.seconds > 0 && r.rel_l2 > 0;
  const double b = power_law_fit(runs, m).second;
  return n >= 3 && b < -0.1 && b > -2.0;
}

void error_tables(std::ostringstream& o, const BenchReport& report, const std::string& what);

}  // namespace

void write_results_csv(const BenchReport& report, const std::filesystem::path& path) {
  std::ostringstream out;
  out << "method,budget,seconds,samples,rel_l2_error,max_bin_error,budget_kind,repeats,"
         "rel_l2_corrected,rel_sum_error,seconds_scene,threads,triangles,reference_error,"
         "p999_bin_error,cpu_seconds";
  // Per recorded order (more than one): its error and its reference's, columns at the end.
  const std::size_t orders = report.reference.order_rel_l2_error.size();
  for (std::size_t k = 0; k < orders; ++k)
    out << fmt::format(",rel_l2_order{0},reference_error_order{0}",
                       report.reference.first_order + int(k));
  out << "\n";
  for (const auto& r : report.runs) {
    out << fmt::format(
        "{},{:g},{:.6g},{},{:.6e},{:.6e},{},{},{:.6e},{:.6e},{:.6g},{},{},{:.6e},{:.6e},{:.6g}",
        r.method, r.budget, r.seconds, r.samples, r.rel_l2, r.max_bin,
        to_string(r.kind), r.repeats, r.rel_l2_corrected, r.rel_sum, r.seconds_scene, r.threads,
        r.triangles, report.reference.rel_l2_error, r.p999_bin, r.cpu_seconds);
    for (std::size_t k = 0; k < orders; ++k)
      out << fmt::format(",{:.6e},{:.6e}", k < r.order_rel_l2.size() ? r.order_rel_l2[k] : 0.0,
                         report.reference.order_rel_l2_error[k]);
    out << "\n";
  }
  write_text_atomically(path, out.str());
}

void write_summary_md(const BenchReport& report, const std::filesystem::path& path) {
  const auto& ref = report.reference;
  const MachineInfo& m = report.machine;
  std::ostringstream o;
  const std::size_t tris = report.runs.empty() ? 0 : report.runs.front().triangles;
  o << fmt::format("# Speed against error: {}\n\n", report.name);
  o << fmt::format("- Scene: {} triangles, {} scan points, {} bins\n", tris, report.scan_points,
                   report.bins);
  o << fmt::format(
      "- Machine: {} ({} hardware threads), {} render thread{}; load average at the "
      "end: {}\n",
      m.cpu_model, m.hardware_threads, report.threads, report.threads == 1 ? "" : "s",
      m.load_average);
  o << fmt::format("- Date: {}; whole bench {}\n", m.date_utc, seconds_str(report.total_seconds));
  o << fmt::format(
      "- Reference: {}, {} samples (two independent halves), estimated relative L2 "
      "error {:.2e}{}; cache key {}{}\n\n",
      ref.method, ref.samples, ref.rel_l2_error,
      ref.seconds > 0 ? fmt::format(", rendered in {}", seconds_str(ref.seconds)) : "", ref.key,
      ref.from_cache ? " (loaded from the cache)" : "");
  o << "Times are the renderer's wall seconds of its estimator passes (scene build excluded). "
       "Errors are relative L2 over the whole transient against the reference (RMS over "
       "repeats); the reference's own error adds in quadrature (`rel_l2_corrected` in "
       "results.csv removes it).\n\n";

  error_tables(o, report, "");
  // Every recorded order on its own (render.bounces with more than one order): the same tables
  // with each run's error of that order.
  const std::size_t orders = report.reference.order_rel_l2_error.size();
  for (std::size_t k = 0; k < orders; ++k) {
    BenchReport view = report;
    for (auto& r : view.runs) {
      r.rel_l2 = k < r.order_rel_l2.size() ? r.order_rel_l2[k] : 0.0;
      r.rel_l2_corrected = k < r.order_rel_l2_corrected.size() ? r.order_rel_l2_corrected[k] : 0.0;
    }
    const int n = report.reference.first_order + int(k);
    o << fmt::format("# Order {} (reference error {:.2e})\n\n", n,
                     report.reference.order_rel_l2_error[k]);
    error_tables(o, view, fmt::format(", order {}", n));
  }

  o << "## Runs\n\n| method | budget | seconds | samples | rel L2 | max bin | p99.9 bin | rel sum |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : report.runs)
    o << fmt::format("| {} | {:g} {} | {:.4g} | {} | {:.3e} | {:.3e} | {:.3e} | {:.2e} |\n",
                     r.method, r.budget, to_string(r.kind), r.seconds, r.samples,
                     r.rel_l2, r.max_bin, r.p999_bin, r.rel_sum);
  o << "\n";
  write_text_atomically(path, o.str());
}

namespace {

// The time-to-1 % table and the equal-time MSE ratios of the runs' rel_l2 (`what` names the
// quantity in the headings: "" for the whole transient, ", order n" for one order).
void error_tables(std::ostringstream& o, const BenchReport& report, const std::string& what) {
  o << fmt::format("## Time to 1 % relative L2 error{}\n\n", what);
  o << "| method | time to 1 % | best error (at) | fitted slope d log e / d log t |\n";
  o << "|---|---|---|---|\n";
  const auto methods = methods_of(report);
  std::vector<std::optional<double>> t1(methods.size());
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const std::string me = methods[i];
    t1[i] = time_to_error(report.runs, me, 0.01);
    const BenchRun* best = nullptr;
    for (const auto& r : report.runs)
      if (r.method == me && (!best || r.rel_l2 < best->rel_l2)) best = &r;
    const auto [a, b] = power_law_fit(report.runs, me);
    std::string t1s;
    if (t1[i]) {
      t1s = seconds_str(*t1[i]);
      const BenchRun* first = nullptr;
      for (const auto& r : report.runs)
        if (r.method == me && (!first || r.seconds < first->seconds)) first = &r;
      if (first && first->rel_l2 <= 0.01) t1s = "<= " + t1s + " (first rung)";
    } else if (fit_is_sane(report.runs, me)) {
      t1s = fmt::format("not reached (power-law extrapolation ~{})",
                        seconds_str(std::exp((std::log(0.01) - a) / b)));
    } else {
      t1s = "not reached";
    }
    o << fmt::format("| {} | {} | {:.2e} ({}) | {:.2f} |\n", me, t1s,
                     best ? best->rel_l2 : 0.0, best ? seconds_str(best->seconds) : "-", b);
  }
  o << "\n";

  const std::string base =
      std::find(methods.begin(), methods.end(), kBaselineMethod) != methods.end()
          ? kBaselineMethod
          : (methods.empty() ? kBaselineMethod : methods.front());
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const std::string other = methods[i];
    if (other == base) continue;
    o << fmt::format("## Equal-time MSE ratio: MSE({}) / MSE({}){}\n\n", base,
                     other, what);
    o << fmt::format(
        "Above 1, {} reaches a lower error in the same time; interpolated in log-log "
        "between ladder points.\n\n",
        other);
    const auto matched = matched_times(report, base, other);
    if (!matched.empty()) {
      o << fmt::format("| seconds | error {} | error {} | MSE ratio |\n|---|---|---|---|\n",
                       base, other);
      for (const auto& mt : matched)
        o << fmt::format("| {} | {:.3e} | {:.3e} | {:.3g} |\n", seconds_str(mt.t), mt.e_base,
                         mt.e_other, (mt.e_base / mt.e_other) * (mt.e_base / mt.e_other));
      double lsum = 0;
      for (const auto& mt : matched) lsum += 2 * std::log(mt.e_base / mt.e_other);
      o << fmt::format("\nGeometric mean over the matched times: **{:.3g}**\n",
                       std::exp(lsum / double(matched.size())));
    } else if (fit_is_sane(report.runs, base)) {
      // No overlap: extrapolate the baseline's power law to each of the other method's runs.
      const auto [ab, bb] = power_law_fit(report.runs, base);
      o << fmt::format(
          "The ladders' time ranges do not overlap: {} extrapolated along its fitted "
          "power law (slope {:.2f}).\n\n| seconds | error {} (extrapolated) | error "
          "{} | MSE ratio |\n|---|---|---|---|\n",
          base, bb, base, other);
      for (const auto& r : report.runs) {
        if (r.method != other || !(r.seconds > 0) || !(r.rel_l2 > 0)) continue;
        const double eb = std::exp(ab + bb * std::log(r.seconds));
        o << fmt::format("| {} | {:.3e} | {:.3e} | {:.3g} |\n", seconds_str(r.seconds), eb,
                         r.rel_l2, (eb / r.rel_l2) * (eb / r.rel_l2));
      }
    } else {
      o << "The ladders' time ranges do not overlap and no power law can be fitted: no ratio.\n";
    }
    const auto jb = std::find(methods.begin(), methods.end(), base) - methods.begin();
    if (t1[i] && std::size_t(jb) < methods.size() && t1[jb])
      o << fmt::format("\nTime-to-1 % speed-up of {} over {}: **{:.3g}x**\n", other,
                       base, *t1[jb] / *t1[i]);
    o << "\n";
  }
}

}  // namespace

std::vector<std::filesystem::path> write_bench_outputs(const BenchReport& report,
                                                       const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::vector<std::filesystem::path> out{dir / "results.csv", dir / "speed_vs_error.png",
                                               dir / "summary.md"};
  write_results_csv(report, out[0]);
  write_speed_plot(report, out[1]);
  write_summary_md(report, out[2]);
  return out;
}

}  // namespace ellipsis
