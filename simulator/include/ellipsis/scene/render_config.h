// The typed render configuration: every key of docs/conventions.md "Configuration", parsed once from
// YAML (render_config.cpp, where each key's default and valid range are written) and validated
// there. Nothing downstream sees YAML. `to_yaml` emits the fully resolved config (defaults
// filled in) for the capture's scene_info.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ellipsis/core/config_node.h"
#include "ellipsis/core/error.h"
#include "ellipsis/core/sensor_config.h"
#include "ellipsis/core/yaml_writer.h"
#include "ellipsis/scene/estimator_options.h"

namespace ellipsis {

enum class ShapeKind { Quad, Disk, Box, Sphere, Glyph, Mesh };

struct ObjectConfig {
  ShapeKind shape = ShapeKind::Quad;
  std::vector<double> size;           // quad [w, h]; disk [r]; box [x, y, z]; sphere [r];
                                      // glyph [w, h, depth]
  std::string text;                   // glyph: its character (0-9, A-Z)
  std::filesystem::path mesh;         // shape: mesh (resolved against the config's directory)
  std::array<double, 3> position{0, 0, 0.5};
  std::array<double, 3> rotation{0, 0, 0};  // degrees, R = Rz Ry Rx, about the object's centre
  double scale = 1.0;
  double albedo = 0.8;
  int tessellation = 0;               // disk: rim segments; sphere: subdivision level (0 = default)
  SourceLocation where;               // of the object's entry, for errors found later (meshes)
};

struct WallConfig {
  std::array<double, 2> size{2.0, 2.0};
  double albedo = 1.0;
  // Paths of order > 3 may visit the wall between hidden vertices (one-sided, albedo rho_w).
  // false: only the first and last vertices lie on the wall (docs/conventions.md "Order n").
  bool interreflect = false;
};

// Which (laser spot, sensor spot) pairs a capture records (docs/conventions.md "Capture modes").
enum class CapturePairing { Confocal, Single, Exhaustive };

struct CaptureConfig {
  CapturePairing mode = CapturePairing::Confocal;
  std::array<int, 2> grid{64, 64};          // the sensor grid (confocal: also the laser's)
  std::array<double, 2> extent{1.0, 1.0};
  std::array<int, 2> laser_grid{64, 64};    // exhaustive: the laser grid (default: grid)
  std::array<double, 2> laser_extent{1.0, 1.0};  // exhaustive (default: extent)
  std::array<double, 2> laser_spot{0.0, 0.0};    // single: the laser spot (x, y) on the wall
  std::array<double, 3> laser_position{-0.5, 0.0, 0.25};
  std::array<double, 3> sensor_position{-0.5, 0.0, 0.25};
};

struct TimeConfig {
  int bins = 512;
  double bin_width = 0.01;  // metres of optical path
  double start = 0.0;       // t_start
  bool include_device_legs = false;
};

struct RenderSettings {
  // The name an estimator registered itself under (render/estimator.h); the render checks it
  // against the registry, naming this key's location (the scene room does not know the
  // estimators, which sit above it).
  std::string method = "ellipsoidal";
  SourceLocation method_location;
  long long samples = 64;
  double time_budget = 0.0;  // seconds; > 0: progressive until spent
  unsigned long long seed = 0;
  bool visibility = true;
  // The keys that one estimator reads, parsed by the estimator's own unit
  // (scene/estimator_options.h), by estimator name; render/ellipsoidal_options.h holds the
  // ellipsoidal estimator's (allocation, guide_rays, visibility_shortcuts).
  std::map<std::string, std::shared_ptr<const EstimatorOptions>> estimator_options;
  // Path orders rendered, inclusive (order = surface interactions, l -> x -> s is 3): paths up
  // to max_order are traced, orders below min_order are traced through but not recorded.
  // render.max_bounces sets max_order; render.bounces: [min, max] filters exact orders.
  int min_order = 3;
  int max_order = 3;
  int orders() const { return max_order - min_order + 1; }
};

struct OutputConfig {
  std::filesystem::path path = "out/render.h5";
  bool previews = true;  // PNG previews beside the capture
  // With more than one order rendered, order n also goes to OUT.order<n>.h5 beside the capture.
  bool per_order = false;
};

struct GroundTruthConfig {
  bool enabled = true;
  std::array<int, 2> resolution{256, 256};
  std::array<double, 2> extent{0.0, 0.0};  // 0 = the capture extent
};

struct RenderConfig {
  std::vector<ObjectConfig> objects;
  WallConfig wall;
  CaptureConfig capture;
  TimeConfig time;
  RenderSettings render;
  OutputConfig output;
  GroundTruthConfig ground_truth;
  SensorConfig sensor;  // core/sensor_config.h
  std::string source;  // the config's file name (or "<built-in default>")
};

const char* to_string(ShapeKind kind);
const char* to_string(CapturePairing mode);

// Parses and validates a whole config; ConfigError with file:line:column on any problem.
RenderConfig parse_render_config(const ConfigNode& root);

// Loads a config file, applies `--set` overrides in order, parses it.
RenderConfig load_render_config(const std::filesystem::path& path,
                                const std::vector<std::string>& overrides = {});

// The built-in default scene: configs/default.yaml of the installation (the bunny), with its
// output path relative to the current directory rather than to the config file.
RenderConfig default_render_config(const std::vector<std::string>& overrides = {});
std::filesystem::path default_config_path();

// The fully resolved config as YAML (every key, defaults filled in), every double exact.
std::string to_yaml(const RenderConfig& config);
// The same map written into `w` (scene_info writes it under `ellipsis_config`).
void write_render_config(YamlWriter& w, const RenderConfig& config);

}  // namespace ellipsis
