// Rendering a config end to end: scene, estimator, progressive passes, capture and ground truth.
//
// Pairs are rendered slab by slab: a slab is every pair of one laser spot for an exhaustive
// capture, and the whole capture otherwise. With a slab sink, each finished slab (float32,
// (sensor, t), sensor_points() x bins) is handed to it and dropped, so an exhaustive render
// holds one slab at a time (peak memory O(one slab + scene)); without one, the slabs are
// gathered into the returned capture's H.
#pragma once

#include <filesystem>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ellipsis/scene/render_config.h"
#include "ellipsis/io/capture.h"
#include "ellipsis/io/capture_orders.h"  // order_capture_path
#include "ellipsis/io/ground_truth.h"

namespace ellipsis {

struct RenderOptions {
  int threads = 0;        // 0 = all hardware threads
  bool progress = false;  // draw a progress bar on stderr
  // Non-empty: render exactly these passes and this many work units (render/pass_schedule.h,
  // PassRecord), whatever render.samples and render.time_budget say. A render's scene_info
  // records its `pass_samples` and `work_units`: this reproduces it bit for bit.
  std::vector<long long> pass_samples;
  std::uint64_t work_units = 0;
};

struct RenderStats {
  double seconds_scene = 0;   // scene build (meshes, Embree)
  double seconds_render = 0;  // estimator passes
  // Process CPU seconds (user + system, every thread) of the estimator passes: on a shared
  // machine, where other processes stretch the wall time, cpu_seconds_render / threads is what
  // the passes would take alone (the bench records both).
  double cpu_seconds_render = 0;
  double seconds_ground_truth = 0;
  long long passes = 0;  // complete passes of the first slab (every slab when time_budget is 0)
  std::uint64_t work_units = 0;     // units done in the first slab (render/pass_schedule.h)
  long long samples_per_point = 0;  // the fewest samples any pair holds (pathtrace: per pair;
                                    // ellipsoidal: per bin); a partial last pass adds to some pairs
  long long samples_per_point_max = 0;  // the most any pair holds (fitted budgets vary them)
  std::vector<long long> pass_samples;  // samples of each segment of each pass (first slab)
  std::size_t triangles = 0;
  int threads = 0;
  std::vector<std::string> warnings;
  // Why orders above 3 are exactly 0 and were not sampled (render/interreflection.h), when they
  // were requested and the scene cannot interreflect; empty otherwise.
  std::string no_interreflection;
  // With more than one order rendered: the total signal (sum over pairs and bins) of each,
  // lowest order first; scene_info records it under `order_energy` (order -> total).
  std::vector<double> order_energy;
};

struct RenderResult {
  Capture capture;           // H empty when the slabs went to a sink
  GroundTruth ground_truth;  // empty (nx = 0) when ground_truth.enabled is false
  RenderStats stats;
  // sensor.model: spad: `capture` holds the counts and this the expected counts (written as
  // OUT.mean.h5); empty (bins = 0) for the ideal sensor.
  Capture mean;
  // With more than one order rendered (and no slab sink): order first_order + i's capture H in
  // order_H[i], same layout as capture.H, whose H is their sum.
  int first_order = 3;
  std::vector<std::vector<float>> order_H;
};

// laser: the slab's laser spot (0 for a confocal or single capture, whose one slab holds every
// pair); slab: sensor_points() x bins floats in pair order.
using SlabSink = std::function<void(std::size_t laser, const float* slab)>;
// With a slab sink and more than one order rendered: each slab's part of path order `order`
// (the same layout; the orders sum to the slab), handed over after the slab itself.
using OrderSlabSink = std::function<void(std::size_t laser, int order, const float* slab)>;

RenderResult render(const RenderConfig& config, const RenderOptions& options = {},
                    const SlabSink& sink = {}, const OrderSlabSink& order_sink = {});

// The capture of order `result.first_order + i` alone (result.order_H[i]): the same header and
// key set as result.capture, scene_info with `order: n` added.
Capture order_capture(const RenderResult& result, std::size_t i);

// Whether a config renders slab by slab (an exhaustive capture): what a caller that streams the
// capture to disk checks.
bool renders_by_slab(const RenderConfig& config);

// The capture header (every field but H) of the render of `config`: mode, grids, bins, timing,
// device positions, and a scene_info with the resolved config (no timings, which a streamed
// file cannot know when its header is written).
Capture render_header(const RenderConfig& config);

}  // namespace ellipsis
