// ellipsis convert IN OUT [--to tal|zaragoza|stanford|exr] [--strict] [--exr-frames]
//                         [--delta-t M] [--t-start M] [--extent EX,EY]
// Converts a capture between the tal layout (.h5), the Zaragoza layout (.hdf5), Stanford .mat
// and EXR x-t streak sets (a directory). Refusals (what OUT's format cannot hold) are exit
// status 2 with the reason, and nothing is written; what a write changes goes to stderr. A tal
// capture's per-order siblings (OUT.order<n>.h5) go onto the Zaragoza bounce axis.
#include <fmt/format.h>

#include <array>
#include <memory>

#include "command.h"
#include "ellipsis/io/capture_convert.h"

namespace ellipsis::app {
namespace {

struct ConvertArgs {
  std::string in, out;
  ConvertOptions options;
  double delta_t = 0.0, t_start = 0.0;
  std::vector<double> extent;
  bool quiet = false;
};

int run_convert(ConvertArgs& a, const CLI::App& sub) {
  if (sub.count("--delta-t")) a.options.read.delta_t = a.delta_t;
  if (sub.count("--t-start")) a.options.read.t_start = a.t_start;
  if (!a.extent.empty()) a.options.read.extent = std::array<double, 2>{a.extent[0], a.extent[1]};
  const ConvertReport r = convert_capture(a.in, a.out, a.options);
  if (!a.quiet || !r.changes.empty()) {
    fmt::print(stderr, "ellipsis convert: {} -> {}: {}\n", r.from, r.to,
               r.changes.empty() ? "exact" : "changed:");
    for (const std::string& change : r.changes) fmt::print(stderr, "  - {}\n", change);
  }
  if (!a.quiet && !r.order_files.empty()) {
    std::string files;
    for (const auto& f : r.order_files)
      files += (files.empty() ? "" : ", ") + f.filename().string();
    fmt::print(stderr,
               "ellipsis convert: orders {}-{} on the bounce axis (slice n-2 = order n) from {}\n",
               r.first_order, r.first_order + int(r.order_files.size()) - 1, files);
  }
  for (const auto& p : r.written) fmt::print("{}\n", p.string());
  return 0;
}

const CommandRegistrar registrar{
    "convert", "Convert a capture between tal .h5, Zaragoza .hdf5, Stanford .mat and EXR streaks",
    45, [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<ConvertArgs>();
      sub.add_option("IN", args->in,
                     "capture: tal .h5, Zaragoza .hdf5, Stanford .mat or a directory of x-t "
                     "streak EXRs (frame_<row>.exr)")
          ->required();
      sub.add_option("OUT", args->out,
                     "output: .h5 (tal), .hdf5 (Zaragoza), .mat (Stanford), DIR/ (EXR streaks)")
          ->required();
      sub.add_option("--to", args->options.to, "output format, overriding OUT's extension")
          ->check(CLI::IsMember({"tal", "zaragoza", "stanford", "exr"}));
      sub.add_flag("--strict", args->options.strict,
                   "refuse (exit 2) unless the conversion is exact");
      sub.add_flag("--exr-frames", args->options.exr_frames,
                   "EXR output: also DIR/transient.exr, every bin as a frame (one multi-channel "
                   "file)");
      sub.add_option("--delta-t", args->delta_t,
                     "bin width in metres of path, for streak EXRs that do not store it")
          ->check(CLI::PositiveNumber);
      sub.add_option("--t-start", args->t_start,
                     "start of bin 0 in metres, for streak EXRs that do not store it (default 0)");
      sub.add_option("--extent", args->extent,
                     "scan extent EX,EY in metres on the default wall, for streak EXRs")
          ->expected(2)
          ->delimiter(',');
      sub.add_flag("--quiet", args->quiet, "no summary on stderr unless something changed");
      return [args, &sub] { return run_convert(*args, sub); };
    }};

}  // namespace
}  // namespace ellipsis::app
