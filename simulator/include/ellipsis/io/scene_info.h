// The capture's `scene_info` string (docs/conventions.md "Output: capture file"): a YAML mapping
// that tal loads with yaml.load. Its `config` key belongs to tal (tal reads
// scene_info['config']['mitsuba_variant'] whenever the key exists), so our resolved render config
// lives under `ellipsis_config`. Files written before that rule hold it under `config`; the
// reader below accepts both.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ellipsis {

// The key our writer uses for the fully resolved render config.
inline constexpr const char* kSceneInfoConfigKey = "ellipsis_config";

// The resolved render config stored in `scene_info` as YAML text: the `ellipsis_config` entry, or
// for older ellipsis files a `config` entry that is not tal's own (it has no `mitsuba_variant`).
// nullopt when scene_info is empty, not a YAML mapping, or holds neither.
std::optional<std::string> stored_render_config(const std::string& scene_info);

// Why tal (diegoroyo/tal, tal.io.read_capture) would fail on this scene_info, or "" when it would
// not: it must parse as YAML to a mapping (or be empty), and a `config` entry must be a mapping
// with a `mitsuba_variant` key, because tal treats it as its own render config.
std::string tal_scene_info_problem(const std::string& scene_info);

// Path orders (docs/path_orders.md): the `order_energy` mapping (order -> total signal) of a
// capture that sums several orders, in increasing order; empty when absent or malformed.
std::vector<std::pair<int, double>> stored_order_energy(const std::string& scene_info);
// The `order` of a per-order capture (OUT.order<n>.h5); nullopt when absent.
std::optional<int> stored_order(const std::string& scene_info);
// scene_info with `order: n` set (a per-order capture's); text that is not a YAML mapping becomes
// a mapping holding only the order.
std::string with_stored_order(const std::string& scene_info, int order);

// The SPAD parameters a scene_info records (its `sensor` entry with model spad): whether it
// detected per pulse (dead_time > 0) and its pulses (`derived.pulses`, 0 when absent); nullopt
// without a spad sensor entry.
struct StoredSensor {
  bool per_pulse = false;
  double pulses = 0.0;
};
std::optional<StoredSensor> stored_sensor(const std::string& scene_info);

// scene_info made readable by tal, for writers of the tal layout: unchanged when
// tal_scene_info_problem is empty; an older file's own `config` entry moves to `ellipsis_config`
// (dropped if that key exists already); text that is not a YAML mapping is kept as the string
// value of `original_scene_info`.
std::string tal_readable_scene_info(const std::string& scene_info);

}  // namespace ellipsis
