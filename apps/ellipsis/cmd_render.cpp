// ellipsis render [CONFIG.yaml] [-o OUT.h5] [--set key.path=value]... [--threads N] [--quiet]
#include <fmt/format.h>

#include <memory>

#include "command.h"
#include "ellipsis/scene/render_config.h"
#include "ellipsis/io/capture_file.h"
#include "ellipsis/io/capture_stream.h"
#include "ellipsis/io/ground_truth.h"
#include "ellipsis/io/scene_info.h"
#include "ellipsis/render/memory_plan.h"
#include "ellipsis/render/previews.h"
#include "ellipsis/render/renderer.h"
#include "ellipsis/render/sensor_model.h"

namespace ellipsis::app {
namespace {

struct RenderArgs {
  std::string config;
  std::string output;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
};

// The summary's word on path orders: nothing for the default (order 3 only).
std::string orders_note(const RenderConfig& config, const RenderStats& s) {
  const auto& r = config.render;
  if (r.max_order == 3) return {};
  std::string note = r.min_order == r.max_order ? fmt::format(", order {}", r.min_order)
                                                : fmt::format(", orders {}-{}", r.min_order, r.max_order);
  if (!s.no_interreflection.empty())
    note += fmt::format(" (orders above 3 exactly 0, not sampled: no interreflection in {})",
                        s.no_interreflection);
  return note;
}

// Samples per point (per point and bin for ellipsoidal): one number, or the range a time
// budget's fitted segments gave (render/pass_schedule.h).
std::string samples_note(const RenderStats& s) {
  if (s.samples_per_point_max > s.samples_per_point)
    return fmt::format("{}-{}", s.samples_per_point, s.samples_per_point_max);
  return fmt::format("{}", s.samples_per_point);
}

int run_render(const RenderArgs& a) {
  RenderConfig config = a.config.empty() ? default_render_config(a.overrides)
                                         : load_render_config(a.config, a.overrides);
  if (!a.output.empty()) config.output.path = std::filesystem::absolute(a.output);

  RenderOptions options;
  options.threads = a.threads;
  options.progress = progress_allowed(a.quiet);
  const auto& out = config.output.path;
  // Sized before anything is allocated or written (render/memory_plan.h). An exhaustive capture
  // streams to disk one laser spot at a time, so only one slab is ever held in memory.
  const bool streamed = renders_by_slab(config);
  check_render_fits(config, streamed, out);
  RenderResult result;
  std::vector<std::filesystem::path> written{out};
  if (streamed) {
    // With per_order, each order's part of a slab streams to its own OUT.order<n>.h5; the sum
    // and the orders appear together or not at all (commit_together).
    const Capture header = render_header(config);
    std::vector<std::unique_ptr<CaptureStreamWriter>> writers;
    writers.push_back(std::make_unique<CaptureStreamWriter>(header, out));
    const int first = config.render.min_order;
    if (config.output.per_order)
      for (int n = first; n <= config.render.max_order; ++n) {
        Capture h = header;
        h.scene_info = with_stored_order(header.scene_info, n);
        writers.push_back(std::make_unique<CaptureStreamWriter>(h, order_capture_path(out, n)));
        written.push_back(writers.back()->path());
      }
    OrderSlabSink order_sink;
    if (config.output.per_order)
      order_sink = [&](std::size_t laser, int order, const float* slab) {
        writers[std::size_t(order - first) + 1]->write_laser_slab(laser, slab);
      };
    result = render(
        config, options,
        [&](std::size_t laser, const float* slab) { writers[0]->write_laser_slab(laser, slab); },
        order_sink);
    std::vector<CaptureStreamWriter*> all;
    for (auto& w : writers) all.push_back(w.get());
    commit_together(all);
  } else {
    result = render(config, options);
    write_tal_capture(result.capture, out);
  }
  for (const auto& w : result.stats.warnings) fmt::print(stderr, "ellipsis: warning: {}\n", w);

  if (config.sensor.spad()) {  // the expected counts beside the measured ones
    const auto mean_path = sensor_mean_path(out);
    write_tal_capture(result.mean, mean_path);
    written.push_back(mean_path);
  }
  if (config.output.per_order)
    for (std::size_t i = 0; i < result.order_H.size(); ++i) {
      const auto path = order_capture_path(out, result.first_order + int(i));
      write_tal_capture(order_capture(result, i), path);
      written.push_back(path);
    }
  if (config.ground_truth.enabled) {
    const auto gt_path = ground_truth_path(out);
    write_ground_truth(result.ground_truth, gt_path);
    written.push_back(gt_path);
  }
  if (config.output.previews && !result.capture.H.empty())
    for (auto& p : write_previews(result.capture, out)) written.push_back(p);

  const auto& s = result.stats;
  fmt::print(stderr,
             "ellipsis render: {} {} {}x{} sensor grid, {} laser spot{}, {} bins, {} triangles, {} "
             "samples, {} thread{}: {:.2f} s render + {:.2f} s scene{} -> {}\n",
             config.render.method, to_string(config.capture.mode),
             config.capture.grid[0], config.capture.grid[1], result.capture.laser_points(),
             result.capture.laser_points() > 1 ? "s" : "",
             config.time.bins, s.triangles, samples_note(s), s.threads, s.threads > 1 ? "s" : "",
             s.seconds_render, s.seconds_scene, orders_note(config, s), out.string());
  for (const auto& p : written) fmt::print("{}\n", p.string());
  return 0;
}

const CommandRegistrar registrar{
    "render",
    "Render an NLOS capture (confocal, single or exhaustive) from a YAML config (the built-in "
    "bunny without one)",
    10, [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<RenderArgs>();
      sub.add_option("config", args->config, "scene config (YAML); default: the built-in scene")
          ->check(CLI::ExistingFile);
      sub.add_option("-o,--output", args->output,
                     "output capture path (.h5), overrides output.path");
      sub.add_option("--set", args->overrides, "override a config key: key.path=value (YAML value)")
          ->allow_extra_args(false);
      sub.add_option("--threads", args->threads, "worker threads (0 = all)")
          ->check(CLI::NonNegativeNumber);
      sub.add_flag("--quiet", args->quiet, "no progress bar (the one-line summary remains)");
      return [args] { return run_render(*args); };
    }};

}  // namespace
}  // namespace ellipsis::app
