#include "ellipsis/render/ellipsoidal_options.h"

namespace ellipsis {

namespace {

constexpr const char* kEstimator = "ellipsoidal";  // its name in the estimator registry
constexpr long long kDefaultGuideRays = 1500000;
constexpr long long kMaxGuideRays = 1LL << 40;
// Between the bunny (3674 triangles: a pass's ~160 samples per scan point open most of its ~230
// clusters) and large_mesh (327680); 2^16. Clusters of 16 triangles of a mesh that size are
// large against a bin: the bunny in 58,784 triangles (16x16 scan, 4 samples, sampler revision
// 21) gives 1.32 % in 0.41 s with one level and 5.52 % in 0.22 s (16 samples: 2.35 % in 0.51 s)
// with clusters; in 235,136 triangles clusters win (3.54 % in 0.40 s, 1.65 % in 0.97 s, against
// one level's 2.55 % in 1.42 s), and so from here on the guide per triangle also thins out
// (1.5e6 rays give 65,536 triangles ~23 anchors, 235,136 ~6). 2^15 before.
constexpr long long kDefaultClusterAbove = 65536;
constexpr long long kMaxTriangles = 1LL << 40;
// Above the mean importance x this, every triangle would take part by roulette at one sample
// per bin: a share that large only adds variance.
constexpr double kMaxRoulette = 100.0;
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
  // cluster_above (default 65536): triangle count above which the two-level choice is used.
  o.cluster_above = render.get_int("cluster_above", kDefaultClusterAbove, 0, kMaxTriangles);
  // roulette (default EllipsoidalOptions::kDefaultRoulette, 0 = off): the share of the mean
  // importance, over the samples per bin, below which triangles take part by Russian roulette.
  o.roulette =
      render.get_double("roulette", EllipsoidalOptions::kDefaultRoulette, 0.0, kMaxRoulette);
  // strips (default true): the strip sampler for the triangles it fits.
  o.strips = render.get_bool("strips", true);
  return o;
}

void EllipsoidalOptions::write(YamlWriter& w) const {
  w.key("visibility_shortcuts").value(visibility_shortcuts);
  w.key("allocation").value(kAllocationNames[int(allocation)]);
  w.key("pair_allocation").value(pair_allocation);
  w.key("guide_rays").value(guide_rays);
  w.key("cluster_above").value(cluster_above);
  w.key("roulette").value(roulette);
  w.key("strips").value(strips);
}

const EllipsoidalOptions& ellipsoidal_options(const RenderConfig& config) {
  static const EllipsoidalOptions defaults;
  const auto it = config.render.estimator_options.find(kEstimator);
  if (it == config.render.estimator_options.end()) return defaults;
  return dynamic_cast<const EllipsoidalOptions&>(*it->second);
}

}  // namespace ellipsis
