#include "ellipsis/render/estimator.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "ellipsis/core/error.h"

namespace ellipsis {

std::vector<EstimatorEntry>& estimator_registry() {
  static std::vector<EstimatorEntry> registry;
  return registry;
}

std::vector<std::string> estimator_names() {
  std::vector<std::string> names;
  for (const auto& e : estimator_registry()) names.push_back(e.name);
  std::sort(names.begin(), names.end());
  return names;
}

void require_estimator(const RenderSettings& render) {
  for (const auto& e : estimator_registry())
    if (e.name == render.method) return;
  throw ConfigError(render.method_location,
                    fmt::format("render.method: no estimator '{}' (registered: {})", render.method,
                                fmt::join(estimator_names(), ", ")));
}

std::unique_ptr<Estimator> make_estimator(const std::string& name, const EstimatorInputs& in) {
  for (const auto& e : estimator_registry())
    if (e.name == name) return e.make(in);
  throw InputError(fmt::format("render.method: no estimator '{}' (registered: {})", name,
                               fmt::join(estimator_names(), ", ")));
}

}  // namespace ellipsis
