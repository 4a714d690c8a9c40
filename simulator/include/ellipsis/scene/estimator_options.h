// Options that belong to one estimator (render.allocation, render.guide_rays and
// render.visibility_shortcuts of the ellipsoidal estimator): the estimator's own unit parses
// and writes them (render/ellipsoidal_options.cpp), and registers its parser here, as it
// registers its factory in render/estimator.h. The registry sits in the scene room because the
// render config is parsed here, below the estimators: parse_render_config runs every registered
// parser on the `render` section (so a key is valid whichever estimator render.method picks,
// and an unknown one is refused with the keys every estimator asked for), and to_yaml writes
// what each returned.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ellipsis/core/config_node.h"
#include "ellipsis/core/yaml_writer.h"

namespace ellipsis {

// An estimator's parsed options; the estimator's unit derives its own struct from it.
struct EstimatorOptions {
  virtual ~EstimatorOptions() = default;
  // Writes its keys, defaults filled in, into the open `render` map of the resolved config.
  virtual void write(YamlWriter& w) const = 0;
};

// Reads the estimator's keys of the `render` section (ConfigError with their location).
using EstimatorOptionsParser =
    std::function<std::shared_ptr<const EstimatorOptions>(const ConfigNode& render)>;

struct EstimatorOptionsEntry {
  std::string estimator;  // its render.method name
  EstimatorOptionsParser parse;
};

// Every registered parser, in static registration order.
std::vector<EstimatorOptionsEntry>& estimator_options_registry();

struct EstimatorOptionsRegistrar {
  EstimatorOptionsRegistrar(std::string estimator, EstimatorOptionsParser parse) {
    estimator_options_registry().push_back({std::move(estimator), std::move(parse)});
  }
};

}  // namespace ellipsis
