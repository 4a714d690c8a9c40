#include "ellipsis/render/renderer.h"

#include <fmt/format.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "ellipsis/core/parallel.h"
#include "ellipsis/core/progress.h"
#include "ellipsis/core/spread_subset.h"
#include "ellipsis/core/version.h"
#include "ellipsis/io/scene_info.h"
#include "ellipsis/render/estimator.h"
#include "ellipsis/render/ground_truth_render.h"
#include "ellipsis/render/interreflection.h"
#include "ellipsis/render/sensor_model.h"
#include "ellipsis/render/memory_plan.h"
#include "ellipsis/render/pass_schedule.h"
#include "ellipsis/render/transient_film.h"
#include "ellipsis/scene/embree_scene.h"
#include "ellipsis/scene/scene.h"

namespace ellipsis {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// User + system CPU seconds of the whole process so far (every thread).
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

// Pairs of one laser spot rendered together by a block (estimator.h): enough to share a laser
// path among sensor spots (pathtrace traces each laser path once per block), few enough that a
// 64 x 64 single-laser capture still splits into 256 tasks for the threads.
constexpr std::size_t kSensorsPerBlock = 16;

// The blocks of the slab [first, first + count): one per pair when every pair has its own laser
// spot (confocal), otherwise runs of kSensorsPerBlock pairs.
std::vector<PairBlock> slab_blocks(const CaptureGeometry& g, std::size_t first, std::size_t count) {
  std::vector<PairBlock> blocks;
  for (std::size_t p = first; p < first + count;) {
    std::size_t n = 1;
    while (n < kSensorsPerBlock && p + n < first + count &&
           g.laser_of_pair(p + n) == g.laser_of_pair(p))
      ++n;
    blocks.push_back({p, n});
    p += n;
  }
  return blocks;
}

// The pilot of a budgeted render (render/pass_schedule.h): a spread subset of a slab's blocks
// (at least one), rendered into scratch rows that are thrown away, its seconds scaled to the
// whole slab. One block in kPilotShare, at most kPilotBlocks: 0.8 % of the bunny's 4096 pairs,
// whose pilot runs (1, 1 and 8 samples) take ~0.04 s.
class Pilot {
 public:
  static constexpr std::size_t kPilotShare = 16, kPilotBlocks = 32;
  // Its own random numbers (what it renders is discarded; the seed only keeps it reproducible).
  static constexpr std::uint64_t kPilotSeedXor = 0x9e3779b97f4a7c15ULL;

  Pilot(const std::vector<PairBlock>& blocks, std::size_t row_doubles) {
    const std::size_t nb = blocks.size();
    if (nb == 0) return;
    const std::size_t n = std::clamp<std::size_t>(nb / kPilotShare, 1, kPilotBlocks);
    std::size_t total = 0, pilot = 0;
    for (const PairBlock& b : blocks) total += b.count;
    for (const std::size_t b : spread_subset(nb, n)) {
      m_blocks.push_back(blocks[b]);
      m_offset.push_back(pilot * row_doubles);
      pilot += blocks[b].count;
    }
    m_scale = double(total) / double(std::max<std::size_t>(pilot, 1));
    m_rows.assign(pilot * row_doubles, 0.0);
  }

  // Seconds of one whole pass of s samples, as the pilot predicts it.
  double seconds_of_pass(const Estimator& estimator, std::uint64_t seed, std::size_t npairs,
                         long long s) {
    std::fill(m_rows.begin(), m_rows.end(), 0.0);
    const RandomStreams streams{seed ^ kPilotSeedXor, 0, npairs};
    const auto t = Clock::now();
    parallel_for(m_blocks.size(), [&](std::size_t i) {
      estimator.render_block(m_blocks[i], s, streams, m_rows.data() + m_offset[i]);
    });
    return seconds_since(t) * m_scale;
  }

 private:
  std::vector<PairBlock> m_blocks;
  std::vector<std::size_t> m_offset;
  std::vector<double> m_rows;
  double m_scale = 1.0;
};

// Doubles of scene_info (timings, energies) at 10 digits; the resolved config at every digit, so
// that it parses back to the same RenderConfig.
constexpr int kSceneInfoDigits = 10;

std::string scene_info_yaml(const RenderConfig& config, const RenderStats* stats,
                            const SensorSummary* sensor) {
  YamlWriter w(kSceneInfoDigits);
  w.begin_map();
  w.key("generator").value("ellipsis");
  w.key("version").value(std::string(version_string()));
  w.key("source").value(config.source);
  w.key("seed").value(config.render.seed);
  if (stats) {
    w.key("passes").value(stats->passes);
    w.key("work_units").value(stats->work_units);
    w.key("samples").value(stats->samples_per_point);
    w.key("pass_samples").flow(stats->pass_samples);
    w.key("threads").value(stats->threads);
    w.key("triangles").value(stats->triangles);
    w.key("timings").begin_map();
    w.key("scene_seconds").value(stats->seconds_scene);
    w.key("render_seconds").value(stats->seconds_render);
    w.key("ground_truth_seconds").value(stats->seconds_ground_truth);
    w.end_map();
    w.key("warnings").begin_seq();
    for (const auto& warning : stats->warnings) w.value(warning);
    w.end_seq();
    if (!stats->order_energy.empty()) {
      w.key("order_energy").begin_map();
      for (std::size_t i = 0; i < stats->order_energy.size(); ++i)
        w.key(config.render.min_order + (long long)i).value(stats->order_energy[i]);
      w.end_map();
    }
    if (!stats->no_interreflection.empty())
      w.key("orders_above_3")
          .value("exactly 0, not sampled: no interreflection in " + stats->no_interreflection);
  }
  if (sensor) {
    w.key("sensor");
    write_sensor_summary(w, config.sensor, *sensor);
  }
  w.key(kSceneInfoConfigKey).precision(kExactDigits);
  write_render_config(w, config);
  w.end_map();
  return w.str();
}

}  // namespace

bool renders_by_slab(const RenderConfig& config) {
  return config.capture.mode == CapturePairing::Exhaustive;
}

Capture order_capture(const RenderResult& result, std::size_t i) {
  Capture c = result.capture;
  c.H = result.order_H.at(i);
  c.scene_info = with_stored_order(c.scene_info, result.first_order + int(i));
  return c;
}

Capture render_header(const RenderConfig& config) {
  Capture cap = capture_header(make_capture_geometry(config), config);
  cap.scene_info = scene_info_yaml(config, nullptr, nullptr);
  return cap;
}

RenderResult render(const RenderConfig& config, const RenderOptions& options,
                    const SlabSink& sink, const OrderSlabSink& order_sink) {
  require_estimator(config.render);
  if (options.work_units > 0 && options.pass_samples.empty())
    throw std::invalid_argument(
        "RenderOptions::work_units replays a pass record: it needs pass_samples too");
  // Sized before anything is allocated (memory_plan.h): refused with the keys to change.
  const bool by_slab = renders_by_slab(config);
  check_render_fits(config, by_slab && sink);

  ThreadLimit limit(options.threads);
  RenderResult result;
  RenderStats& stats = result.stats;
  stats.threads = limit.threads();

  // Built first so that a bad measured-response file fails before the render.
  std::optional<SensorModel> sensor_model;
  if (config.sensor.spad()) sensor_model.emplace(config.sensor, config.time.bin_width);
  // The sensor needs the whole capture (photons.peak scales by its brightest bin), which a
  // streamed render never holds.
  if (sensor_model && sink)
    throw InputError(config.source + ": sensor.model: spad needs the whole capture in memory; "
                     "it is not available for exhaustive captures, which render laser by laser");

  auto t0 = Clock::now();
  const Scene scene = build_scene(config);
  const EmbreeScene rays(scene);
  const CaptureGeometry geometry = make_capture_geometry(config);
  const std::unique_ptr<Estimator> estimator =
      make_estimator(config.render.method, {scene, rays, geometry, config});
  stats.seconds_scene = seconds_since(t0);
  stats.triangles = scene.triangle_count();
  stats.warnings = scene.warnings;
  if (config.render.max_order > 3) stats.no_interreflection = no_interreflection_reason(scene, config);

  Capture& cap = result.capture;
  cap = capture_header(geometry, config);
  const std::size_t npairs = geometry.pairs();
  const std::size_t bins = std::size_t(geometry.bins);
  const std::size_t nslabs = by_slab ? geometry.lasers.size() : 1;
  const std::size_t slab_pairs = npairs / nslabs;
  if (!sink) cap.H.assign(npairs * bins, 0.0f);
  const int orders = config.render.orders();
  result.first_order = config.render.min_order;
  if (!sink && orders > 1) result.order_H.assign(std::size_t(orders), std::vector<float>(npairs * bins));
  TransientFilm film(slab_pairs, geometry.bins, orders);
  std::vector<float> slab(sink ? slab_pairs * bins : 0);
  std::vector<std::vector<float>> order_slabs(
      sink && order_sink && orders > 1 ? std::size_t(orders) : 0,
      std::vector<float>(slab_pairs * bins));

  // The passes of each slab (render/pass_schedule.h): random streams per (pass, pair), units
  // claimed in order, so the result depends on the seed and the pass record only. A time budget
  // is shared evenly among the slabs, and each slab fits its passes to its share.
  t0 = Clock::now();
  const double cpu0 = process_cpu_seconds();
  const double budget = config.render.time_budget / double(nslabs);
  const bool show = options.progress;
  std::optional<PassRecord> replay;
  UnitCost unit_cost;  // carried from slab to slab: the pilot runs for the first only
  if (!options.pass_samples.empty()) replay = PassRecord{0, options.pass_samples, options.work_units};
  for (std::size_t i = 0; i < nslabs; ++i) {
    const std::size_t first = i * slab_pairs;
    const std::vector<PairBlock> blocks = slab_blocks(geometry, first, slab_pairs);
    film.clear();
    const std::string label = nslabs > 1 ? fmt::format("laser {}/{}", i + 1, nslabs) : "render";
    ProgressBar bar(label, blocks.size(), show);
    PassLimits limits;
    limits.budget_seconds = budget;
    limits.samples = config.render.samples;
    limits.model = &unit_cost;
    if (replay) {
      replay->blocks = blocks.size();
      limits.replay = &*replay;
    }
    std::optional<Pilot> pilot;  // built when a budget asks for it
    const PassRecord rec = run_passes(
        blocks.size(), limits,
        [&](long long s) {
          if (!pilot) pilot.emplace(blocks, bins * std::size_t(orders));
          return pilot->seconds_of_pass(*estimator, config.render.seed, npairs, s);
        },
        [&](std::uint64_t pass, std::size_t b, long long s) {
          const RandomStreams streams{config.render.seed, pass, npairs};
          estimator->render_block(blocks[b], s, streams, film.row(blocks[b].first_pair - first));
          if (pass == 0) bar.advance();
        });
    bar.finish();
    // Each block by its own sample total (the blocks of a last, partial pass have one more).
    const std::vector<long long> block_samples = rec.block_samples();
    if (i == 0) {
      stats.passes = (long long)rec.complete_passes();
      stats.work_units = rec.units;
      const auto [fewest, most] = std::minmax_element(block_samples.begin(), block_samples.end());
      stats.samples_per_point = fewest == block_samples.end() ? 0 : *fewest;
      stats.samples_per_point_max = most == block_samples.end() ? 0 : *most;
      stats.pass_samples = rec.samples;
    }
    std::vector<double> block_norm(blocks.size());
    for (std::size_t b = 0; b < blocks.size(); ++b) block_norm[b] = 1.0 / double(block_samples[b]);
    std::vector<double> pair_norm(slab_pairs);
    for (std::size_t b = 0; b < blocks.size(); ++b)
      for (std::size_t j = 0; j < blocks[b].count; ++j)
        pair_norm[blocks[b].first_pair - first + j] = block_norm[b];
    float* out = sink ? slab.data() : cap.H.data() + first * bins;
    for (std::size_t p = 0; p < slab_pairs; ++p) {
      const double* row = film.row(p);
      const double norm = pair_norm[p];
      for (std::size_t k = 0; k < bins; ++k) {
        // The capture holds the sum of the rendered orders (summed in double, then rounded).
        double v = 0.0;
        for (int o = 0; o < orders; ++o) {
          const double vo = row[std::size_t(o) * bins + k] * norm;
          if (!std::isfinite(vo))
            throw RuntimeError(fmt::format("non-finite value at pair {} bin {} order {}", first + p,
                                           k, result.first_order + o));
          if (!result.order_H.empty()) result.order_H[std::size_t(o)][(first + p) * bins + k] = float(vo);
          if (!order_slabs.empty()) order_slabs[std::size_t(o)][p * bins + k] = float(vo);
          v += vo;
        }
        out[p * bins + k] = float(v);
      }
    }
    if (sink) sink(by_slab ? i : 0, slab.data());
    for (std::size_t o = 0; o < order_slabs.size(); ++o)
      order_sink(by_slab ? i : 0, result.first_order + int(o), order_slabs[o].data());
  }
  stats.seconds_render = seconds_since(t0);
  stats.cpu_seconds_render = process_cpu_seconds() - cpu0;
  for (const auto& h : result.order_H) {
    double e = 0.0;
    for (float v : h) e += v;
    stats.order_energy.push_back(e);
  }

  if (config.ground_truth.enabled) {
    t0 = Clock::now();
    result.ground_truth = render_ground_truth(scene, rays, config.ground_truth.resolution,
                                              config.ground_truth.extent);
    stats.seconds_ground_truth = seconds_since(t0);
  }
  // The sensor acts on the normalised radiometric bins (sensor_model.h); ideal: unchanged.
  SensorSummary sensor;
  if (sensor_model) result.mean = sensor_model->apply(cap, &sensor);
  cap.scene_info = scene_info_yaml(config, &stats, sensor_model ? &sensor : nullptr);
  result.mean.scene_info = cap.scene_info;
  return result;
}

}  // namespace ellipsis
