#include "ellipsis/scene/estimator_options.h"

namespace ellipsis {

std::vector<EstimatorOptionsEntry>& estimator_options_registry() {
  static std::vector<EstimatorOptionsEntry> registry;
  return registry;
}

}  // namespace ellipsis
