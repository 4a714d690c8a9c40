// The ellipsoidal estimator's own keys of the `render` section, parsed by its unit
// (ellipsoidal_options.cpp, registered in scene/estimator_options.h) and read by
// ellipsoidal.cpp. docs/configuration.md lists them.
#pragma once

#include "ellipsis/scene/estimator_options.h"
#include "ellipsis/scene/render_config.h"

namespace ellipsis {

struct EllipsoidalOptions final : EstimatorOptions {
  // visibility_shortcuts: skip occlusion rays where they provably cannot be blocked
  // (ellipsoidal.cpp): one planar scene, or a single convex object. false forces a ray per
  // connection (for checks).
  bool visibility_shortcuts = true;
  // allocation: how a scan point's samples x (bins it can reach) are spread over its bins, at
  // least one each, so that `samples` is the mean per bin:
  //   deviation (default): in proportion to each bin's estimated standard deviation, i.e. its
  //     estimated signal, scaled up where the visibility guide expects part of it occluded;
  //   proportional: in proportion to each bin's estimated signal;
  //   uniform: exactly `samples` in every reachable bin.
  enum class Allocation { Deviation, Proportional, Uniform };
  Allocation allocation = Allocation::Deviation;
  // pair_allocation (default true; not with uniform): a scan point's samples follow its
  // estimated standard deviation (the sum of its bins' allocation weights) against the scan's
  // mean, between 1/4 and 4 x `samples` per bin, so that `samples` stays about the mean (Neyman
  // allocation across scan points; the reference mean comes from spread scan points).
  bool pair_allocation = true;
  // guide_rays (with visibility): at most this many rays from a coarse lattice of scan points to
  // the triangles' centroids, which steer the triangle choice away from hidden triangles (an
  // importance heuristic; the estimate stays unbiased). 0 turns it off.
  long long guide_rays = 1500000;
  // cluster_above: scenes with more triangles than this pick a cluster of triangles first and
  // set up only the clusters their samples pick (render/ellipsoidal_connection.h); 0: always.
  // Below it every scan point sets up every triangle it can reach, the better choice while
  // a pass's samples would open most clusters anyway.
  long long cluster_above = 65536;
  // roulette (>= 0; 0: off): a scan point's triangles whose importance is below roulette /
  // samples x its mean take part by Russian roulette (EllipsoidalConnection::set_roulette;
  // docs/rendering.md, "Roulette"): unbiased, and the setup skips most of them.
  double roulette = kDefaultRoulette;
  // On the bunny (64x64, 4 seeds at 1 sample, 3 at 6, against the reference; docs/bench.md
  // "2026-12-25 (morning)"): 1 sample 3.61 % at 0, 3.30 % at 0.5 (3.54 / 3.42 / 3.61 / 5.14 % at
  // 0.25 / 0.75 / 1 / 2), the 32x32 pass's instructions -17 % at 0.5 and -22 % at 1; 6 samples
  // 0.960 / 0.952 / 0.979 / 1.034 % at 0 / 0.5 / 1 / 2 for -4.0 / -5.3 / -7.6 %.
  static constexpr double kDefaultRoulette = 0.5;
  // strips: a triangle whose path length rises along every line of the strip parametrization
  // takes its samples uniformly by area in its part of the bin, instead of a tau from the tent or
  // the measured rates and a point on that tau's section (ConnectionMesh::strips;
  // docs/rendering.md, "Strips"): both exact in their bin, the strips with less variance.
  bool strips = true;

  void write(YamlWriter& w) const override;
};

// Reads the keys above from the `render` section (their defaults when absent).
EllipsoidalOptions parse_ellipsoidal_options(const ConfigNode& render);

// The options `config` was parsed with; the defaults for a config built in code.
const EllipsoidalOptions& ellipsoidal_options(const RenderConfig& config);

}  // namespace ellipsis
