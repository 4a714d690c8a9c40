#include "ellipsis/render/ellipsoidal_options.h"

namespace ellipsis {

namespace {

constexpr const char* kEstimator = "ellipsoidal";  // its name in the estimator registry
constexpr long long kDefaultGuideRays = 1500000;
constexpr long long kMaxGuideRays = 1LL << 40;
// Between the bunny (3674 triangles: a pass's ~160 samples per scan point open most of its ~230
// clusters) and large_mesh (327680); 2^15.
constexpr long long kDefaultClusterAbove = 32768;
constexpr long long kMaxTriangles = 1LL << 40;
// render.allocation's values, in the order of EllipsoidalOptions::Allocation.
constexpr const char* kAllocationNames[] = {"deviation", "proportional", "uniform"};

const EstimatorOptionsRegistrar registrar{
    kEstimator, [](const ConfigNode& render) -> std::shared_ptr<const EstimatorOptions> {
      return std::make_shared<EllipsoidalOptions>(parse_ellipsoidal_options(render));
    }};

}  // namespace

EllipsoidalOptions parse_ellipsoidal_options(const ConfigNode& render) {
  EllipsoidalOptions o;
  // visibility_shortcuts (default true): exact shortcuts for occlusion, see ellipsoidal.cpp.
  o.visibility_shortcuts = render.get_bool("visibility_shortcuts", true);
  // allocation (default deviation): how the samples of a scan point are spread over its bins;
  // `samples` is then the mean per bin.
  const std::string allocation =
      render.get_choice("allocation", kAllocationNames[0],
                        {kAllocationNames[0], kAllocationNames[1], kAllocationNames[2]});
  for (int i = 0; i < 3; ++i)
    if (allocation == kAllocationNames[i]) o.allocation = EllipsoidalOptions::Allocation(i);
  // pair_allocation (default true): samples across scan points by their estimated deviation.
  o.pair_allocation = render.get_bool("pair_allocation", true);
  // guide_rays (default 1.5e6, 0 = off): budget of the visibility guide.
  o.guide_rays = render.get_int("guide_rays", kDefaultGuideRays, 0, kMaxGuideRays);
  // cluster_above (default 32768): triangle count above which the two-level choice is used.
  o.cluster_above = render.get_int("cluster_above", kDefaultClusterAbove, 0, kMaxTriangles);
  return o;
}

void EllipsoidalOptions::write(YamlWriter& w) const {
  w.key("visibility_shortcuts").value(visibility_shortcuts);
  w.key("allocation").value(kAllocationNames[int(allocation)]);
  w.key("pair_allocation").value(pair_allocation);
  w.key("guide_rays").value(guide_rays);
  w.key("cluster_above").value(cluster_above);
}

const EllipsoidalOptions& ellipsoidal_options(const RenderConfig& config) {
  static const EllipsoidalOptions defaults;
  const auto it = config.render.estimator_options.find(kEstimator);
  if (it == config.render.estimator_options.end()) return defaults;
  return dynamic_cast<const EllipsoidalOptions&>(*it->second);
}

}  // namespace ellipsis
