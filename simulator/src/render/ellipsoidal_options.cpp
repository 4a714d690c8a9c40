#include "ellipsis/render/ellipsoidal_options.h"

namespace ellipsis {

namespace {

constexpr const char* kEstimator = "ellipsoidal";  // its name in the estimator registry
constexpr long long kDefaultGuideRays = 1500000;
constexpr long long kMaxGuideRays = 1LL << 40;

const EstimatorOptionsRegistrar registrar{
    kEstimator, [](const ConfigNode& render) -> std::shared_ptr<const EstimatorOptions> {
      return std::make_shared<EllipsoidalOptions>(parse_ellipsoidal_options(render));
    }};

}  // namespace

EllipsoidalOptions parse_ellipsoidal_options(const ConfigNode& render) {
  EllipsoidalOptions o;
  // visibility_shortcuts (default true): exact shortcuts for occlusion, see ellipsoidal.cpp.
  o.visibility_shortcuts = render.get_bool("visibility_shortcuts", true);
  // allocation (default proportional): how the samples of a scan point are spread over its
  // bins; `samples` is then the mean per bin.
  o.proportional_allocation =
      render.get_choice("allocation", "proportional", {"proportional", "uniform"}) == "proportional";
  // guide_rays (default 1.5e6, 0 = off): budget of the visibility guide.
  o.guide_rays = render.get_int("guide_rays", kDefaultGuideRays, 0, kMaxGuideRays);
  return o;
}

void EllipsoidalOptions::write(YamlWriter& w) const {
  w.key("visibility_shortcuts").value(visibility_shortcuts);
  w.key("allocation").value(proportional_allocation ? "proportional" : "uniform");
  w.key("guide_rays").value(guide_rays);
}

const EllipsoidalOptions& ellipsoidal_options(const RenderConfig& config) {
  static const EllipsoidalOptions defaults;
  const auto it = config.render.estimator_options.find(kEstimator);
  if (it == config.render.estimator_options.end()) return defaults;
  return dynamic_cast<const EllipsoidalOptions&>(*it->second);
}

}  // namespace ellipsis
