#include "ellipsis/io/scene_info.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>

namespace ellipsis {

namespace {

std::optional<YAML::Node> load_mapping(const std::string& text) {
  try {
    YAML::Node root = YAML::Load(text);
    if (root.IsMap()) return root;
  } catch (const YAML::Exception&) {
  }
  return std::nullopt;
}

std::string emit(const YAML::Node& node) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << node;
  return std::string(e.c_str()) + "\n";
}

}  // namespace

std::optional<std::string> stored_render_config(const std::string& scene_info) {
  const std::optional<YAML::Node> root = load_mapping(scene_info);
  if (!root) return std::nullopt;
  if (const YAML::Node ours = (*root)[kSceneInfoConfigKey]; ours && ours.IsMap()) return emit(ours);
  // Older ellipsis files: the same mapping under `config` (never tal's: no mitsuba_variant).
  if (const YAML::Node legacy = (*root)["config"];
      legacy && legacy.IsMap() && !legacy["mitsuba_variant"])
    return emit(legacy);
  return std::nullopt;
}

std::string tal_scene_info_problem(const std::string& scene_info) {
  if (scene_info.empty()) return "";
  YAML::Node root;
  try {
    root = YAML::Load(scene_info);
  } catch (const YAML::Exception& e) {
    return std::string("scene_info is not valid YAML: ") + e.what();
  }
  if (root.IsNull()) return "";
  if (!root.IsMap()) return "scene_info is not a YAML mapping";
  // Python's yaml.safe_load refuses a map or sequence as a key (unhashable).
  for (const auto& entry : root)
    if (!entry.first.IsScalar())
      return "scene_info has a key that is not a name (a YAML map or sequence)";
  const YAML::Node config = root["config"];
  if (!config) return "";
  if (!config.IsMap() || !config["mitsuba_variant"])
    return "scene_info has a 'config' entry without 'mitsuba_variant' (tal reads it as its own "
           "render config and fails with KeyError)";
  return "";
}

std::vector<std::pair<int, double>> stored_order_energy(const std::string& scene_info) {
  std::vector<std::pair<int, double>> out;
  const std::optional<YAML::Node> root = load_mapping(scene_info);
  if (!root) return out;
  const YAML::Node energy = (*root)["order_energy"];
  if (!energy || !energy.IsMap()) return out;
  try {
    for (const auto& kv : energy) out.emplace_back(kv.first.as<int>(), kv.second.as<double>());
  } catch (const YAML::Exception&) {
    return {};
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<int> stored_order(const std::string& scene_info) {
  const std::optional<YAML::Node> root = load_mapping(scene_info);
  if (!root) return std::nullopt;
  const YAML::Node order = (*root)["order"];
  if (!order || !order.IsScalar()) return std::nullopt;
  try {
    return order.as<int>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

std::string with_stored_order(const std::string& scene_info, int order) {
  YAML::Node root = load_mapping(scene_info).value_or(YAML::Node(YAML::NodeType::Map));
  root["order"] = order;
  return emit(root);
}

std::optional<StoredSensor> stored_sensor(const std::string& scene_info) {
  if (scene_info.empty()) return std::nullopt;
  try {
    const YAML::Node info = YAML::Load(scene_info);
    const YAML::Node s = info.IsMap() ? info["sensor"] : YAML::Node();
    if (!s || !s.IsMap() || !s["model"] || s["model"].as<std::string>() != "spad")
      return std::nullopt;
    StoredSensor r;
    r.per_pulse = s["dead_time"] && s["dead_time"].as<double>() > 0;
    if (s["derived"] && s["derived"]["pulses"]) r.pulses = s["derived"]["pulses"].as<double>();
    return r;
  } catch (const YAML::Exception&) {
    return std::nullopt;  // not ours: no recorded sensor
  }
}

std::string tal_readable_scene_info(const std::string& scene_info) {
  if (tal_scene_info_problem(scene_info).empty()) return scene_info;
  std::optional<YAML::Node> root = load_mapping(scene_info);
  // A key that is not a name ("? [a]: 1", from a foreign file) cannot be moved: wrapped whole.
  bool named_keys = root.has_value();
  if (root)
    for (const auto& entry : *root) named_keys = named_keys && entry.first.IsScalar();
  if (named_keys) {
    YAML::Node fixed(YAML::NodeType::Map);
    for (const auto& entry : *root) {
      const std::string key = entry.first.Scalar();
      if (key != "config") fixed[key] = entry.second;
    }
    if (!fixed[kSceneInfoConfigKey]) fixed[kSceneInfoConfigKey] = (*root)["config"];
    return emit(fixed);
  }
  YAML::Node wrapped(YAML::NodeType::Map);
  wrapped["original_scene_info"] = scene_info;
  return emit(wrapped);
}

}  // namespace ellipsis
