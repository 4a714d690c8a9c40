// The ellipsoidal estimator against independent references: the contract's infinite-plane
// value, a polar-quadrature reference for finite patches (tests/render/patch_reference.h), the
// path tracer, and hard geometric cases. Statistical bounds: per-bin errors are judged against
// the spread of R independent seeds (standard error of their mean), |z| < 5 per bin.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "ellipsis/render/renderer.h"
#include "render/patch_reference.h"
#include "render/transient_stats.h"

namespace ellipsis {
namespace {

using test::BinStats;
using test::compare;
using test::expect_same_mean;
using test::parse;
using test::replicate;
using test::V3;

std::string quad_scene(const V3& p, const std::array<double, 3>& rot, double w, double h,
                       double albedo, const std::string& time, long long samples) {
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "scene: {objects: [{shape: quad, size: [%.17g, %.17g], position: [%.17g, %.17g, %.17g],"
      " rotation: [%.17g, %.17g, %.17g], albedo: %.17g}]}\n"
      "capture: {grid: [1, 1], extent: [0.01, 0.01]}\n"
      "time: %s\nrender: {method: ellipsoidal, samples: %lld}\nground_truth: {enabled: false}\n",
      w, h, p.x(), p.y(), p.z(), rot[0], rot[1], rot[2], albedo, time.c_str(), samples);
  return buf;
}

TEST(Ellipsoidal, InfinitePlaneCheckValue) {
  // 40 m quad at z = 0.5; bins up to r = 1.5 m stay on it. The confocal sphere section of a
  // plane is a full circle here: the estimator is nearly exact, so the bound is tight.
  const RenderConfig c = parse(quad_scene(V3(0, 0, 0.5), {0, 0, 0}, 40, 40, 0.8,
                                          "{bins: 20, bin_width: 0.1, start: 1.0}", 64));
  const BinStats got = replicate(c, 16);
  std::vector<double> ref(20);
  const double k = (1 / std::numbers::pi) * (1 / std::numbers::pi) * (0.8 / std::numbers::pi);
  for (int b = 0; b < 20; ++b) {
    const double r0 = (1.0 + 0.1 * b) / 2, r1 = r0 + 0.05;
    ref[b] = k * std::numbers::pi * std::pow(0.5, 4) / 3 * (std::pow(r0, -6) - std::pow(r1, -6));
  }
  const double rel = compare(got, ref, "plane");
  EXPECT_LT(rel, 1e-3);
  std::printf("ellipsoidal plane check: relative L2 error %.3g\n", rel);
}

struct PatchCase {
  double depth, tilt;
  V3 offset;
};

TEST(Ellipsoidal, FinitePatchesAgainstQuadrature) {
  std::vector<PatchCase> cases;
  for (double depth : {0.3, 0.7, 1.5})
    for (double tilt : {0.0, 45.0, 80.0}) cases.push_back({depth, tilt, V3(0.12, -0.07, 0)});
  cases.push_back({0.5, 30.0, V3(0.0, 0.0, 0)});  // scan point under the centre
  cases.push_back({0.5, 0.0, V3(0.6, 0.4, 0)});   // patch far off-axis
  for (const PatchCase& pc : cases) {
    const V3 pos = pc.offset + V3(0, 0, pc.depth);
    const std::array<double, 3> rot{pc.tilt, 0, 0};
    const double dt = 0.004 * pc.depth / 0.3;
    const double t0 = 2 * pc.depth * 0.8;
    char time[128];
    std::snprintf(time, sizeof time, "{bins: 160, bin_width: %.17g, start: %.17g}", dt, t0);
    const RenderConfig c = parse(quad_scene(pos, rot, 0.3, 0.3, 0.7, time, 48));
    const BinStats got = replicate(c, 32);
    test::PatchReference ref_int{1.0, 0.7, 8192};
    const auto ref =
        ref_int.bins(V3(0, 0, 0), test::quad_corners(pos, rot, 0.3, 0.3), {}, t0, dt, 160);
    const std::string what =
        "patch depth " + std::to_string(pc.depth) + " tilt " + std::to_string(pc.tilt);
    const double rel = compare(got, ref, what);
    EXPECT_LT(rel, 0.01) << what;
    std::printf("%s: relative L2 %.4f\n", what.c_str(), rel);
  }
}

TEST(Ellipsoidal, OcclusionRemovesTheShadow) {
  // Back quad 0.6 m at z = 1.0, front quad 0.1 m at z = 0.5, scan point at the origin. The
  // shadow on the back plane is the front quad projected from s: a 0.2 m square.
  const std::string scene =
      "scene: {objects: [{shape: quad, size: [0.6, 0.6], position: [0, 0, 1.0]},"
      "{shape: quad, size: [0.1, 0.1], position: [0, 0, 0.5]}]}\n"
      "capture: {grid: [1, 1], extent: [0.01, 0.01]}\n"
      "time: {bins: 160, bin_width: 0.01, start: 0.905}\n"
      "render: {method: ellipsoidal, samples: 48}\nground_truth: {enabled: false}\n";
  const BinStats got = replicate(parse(scene), 32);
  test::PatchReference ref_int{1.0, 0.8, 8192};
  const auto back = test::quad_corners(V3(0, 0, 1.0), {0, 0, 0}, 0.6, 0.6);
  const auto front = test::quad_corners(V3(0, 0, 0.5), {0, 0, 0}, 0.1, 0.1);
  const auto shadow = test::quad_corners(V3(0, 0, 1.0), {0, 0, 0}, 0.2, 0.2);
  auto ref = ref_int.bins(V3::Zero(), back, shadow, 0.905, 0.01, 160);
  const auto ref_front = ref_int.bins(V3::Zero(), front, {}, 0.905, 0.01, 160);
  const auto unshadowed = ref_int.bins(V3::Zero(), back, {}, 0.905, 0.01, 160);
  for (int k = 0; k < 160; ++k) ref[k] += ref_front[k];
  const double rel = compare(got, ref, "occlusion");
  EXPECT_LT(rel, 0.01);
  // Bin 109 (L in [1.995, 2.005), rho < 0.071 m on the back plane) lies wholly in the shadow,
  // bin 110 (rho up to 0.123 m) partly.
  EXPECT_EQ(ref[109], 0.0);
  EXPECT_EQ(got.mean[109], 0.0);
  EXPECT_GT(unshadowed[109], 0.0);
  EXPECT_LT(got.mean[110], 0.7 * unshadowed[110]);
}

// The bunny at low resolution (occlusion everywhere), `grid`^2 points over 0.6 m, `bins` bins
// over [0.9, 2.5) m, with the given render keys.
std::string low_res_bunny(int grid, const std::string& render_keys, int bins = 40) {
  char time[96];
  std::snprintf(time, sizeof time, "time: {bins: %d, bin_width: %.17g, start: 0.9}\n", bins,
                1.6 / bins);
  return "scene: {objects: [{shape: mesh, mesh: configs/meshes/bunny.obj, position: [0, 0, 0.7],"
         " rotation: [0, 180, 0], scale: 0.052}]}\n"
         "capture: {grid: [" +
         std::to_string(grid) + ", " + std::to_string(grid) + "], extent: [0.6, 0.6]}\n" + time +
         "ground_truth: {enabled: false}\nrender: {" + render_keys + "}\n";
}

TEST(Ellipsoidal, AgreesWithPathtraceOnTheBunny) {
  RenderConfig e = parse(low_res_bunny(2, "method: ellipsoidal, samples: 32"), ELLIPSIS_SOURCE_DIR);
  RenderConfig p =
      parse(low_res_bunny(2, "method: pathtrace, samples: 200000"), ELLIPSIS_SOURCE_DIR);
  for (int point = 0; point < 4; point += 3) {
    const BinStats a = replicate(e, 16, point), b = replicate(p, 8, point);
    expect_same_mean(a, b, "point " + std::to_string(point));
  }
}

// The bunny's surface in 16x its triangles (midpoint subdivision, tessellation 2: 58,784, above
// render.cluster_above 32768, so the two-level choice) has the same transient as the 3674-triangle
// bunny (the one-level choice): two independent estimators of one integral. The fine one gets
// 32 seeds: its late bins are skewed (a few samples at twice the median), and 12 seeds
// underestimated such a bin's standard error (z = 5.4 where 80 seeds give 0.9). The coarse one
// 24: with render.roulette its first 12 seeds all missed a rare pick in point 0's bin 14 (their
// se 1.8e-7, four groups of 12 give 0.2-1.4e-6, and the 48 seeds' mean is that of the roulette
// turned off, 1.92 against 1.90e-5, se 0.06e-5).
TEST(Ellipsoidal, SubdividedMeshKeepsTheMean) {
  const RenderConfig coarse =
      parse(low_res_bunny(2, "method: ellipsoidal, samples: 16"), ELLIPSIS_SOURCE_DIR);
  std::string fine_text =
      low_res_bunny(2, "method: ellipsoidal, samples: 16, cluster_above: 32768");
  fine_text.replace(fine_text.find("scale: 0.052"), 12, "scale: 0.052, tessellation: 2");
  const RenderConfig fine = parse(fine_text, ELLIPSIS_SOURCE_DIR);
  ASSERT_EQ(fine.objects.at(0).tessellation, 2);
  for (int point = 0; point < 4; point += 3) {
    const BinStats a = replicate(coarse, 24, point), b = replicate(fine, 32, point);
    expect_same_mean(a, b, "point " + std::to_string(point));
  }
}

TEST(Ellipsoidal, AllocationAndVisibilityGuideKeepTheMean) {
  // Proportional allocation and the visibility guide only move samples: the expectation is the
  // same as with uniform allocation and no guide. guide_rays = 16 x the triangle count on a
  // 6 x 6 grid gives anchors at stride 2, so points 1 and 3 of each row use interpolated bits.
  const long long rays = 16 * 3674;
  const RenderConfig guided = parse(
      low_res_bunny(6, "method: ellipsoidal, samples: 16, guide_rays: " + std::to_string(rays)),
      ELLIPSIS_SOURCE_DIR);
  const RenderConfig plain = parse(
      low_res_bunny(6, "method: ellipsoidal, samples: 16, allocation: uniform, guide_rays: 0"),
      ELLIPSIS_SOURCE_DIR);
  for (int point : {0, 7, 21}) {  // (0, 0) an anchor; (1, 1) and (3, 3) interpolated
    // 24 seeds: with 12, a tail bin at 2e-4 of the peak reached z = 5.1 (rare picks again).
    const BinStats a = replicate(guided, 24, point), b = replicate(plain, 24, point);
    expect_same_mean(a, b, "point " + std::to_string(point));
  }
  // pair_allocation moves samples between scan points: a corner point (fewer than `samples`
  // per bin) and a central one (more) keep their means.
  RenderConfig per_point = guided;
  const RenderConfig same_share = parse(
      low_res_bunny(6, "method: ellipsoidal, samples: 16, pair_allocation: false, guide_rays: " +
                           std::to_string(rays)),
      ELLIPSIS_SOURCE_DIR);
  for (int point : {0, 14}) {
    const BinStats a = replicate(per_point, 12, point), b = replicate(same_share, 12, point);
    expect_same_mean(a, b, "pair allocation, point " + std::to_string(point));
  }
}

// The seed-pair error of a whole capture: relative L2 (||A - B|| / sqrt 2 / ||mean||) and the
// tail, the 99.9th percentile of |A - B| / sqrt 2 / mean over the bins with >= 1 % of the peak.
struct SeedPairError {
  double rel_l2, p999;
};

SeedPairError seed_pair_error(const RenderConfig& base) {
  RenderConfig c = base;
  c.render.seed = 1;
  const auto a = render(c, {}).capture.H;
  c.render.seed = 2;
  const auto b = render(c, {}).capture.H;
  double d2 = 0, m2 = 0, peak = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d2 += double(a[i] - b[i]) * (a[i] - b[i]);
    m2 += 0.25 * double(a[i] + b[i]) * (a[i] + b[i]);
    peak = std::max(peak, 0.5 * (double(a[i]) + b[i]));
  }
  std::vector<double> rel;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double m = 0.5 * (double(a[i]) + b[i]);
    if (m >= 0.01 * peak) rel.push_back(std::abs(double(a[i]) - b[i]) / std::sqrt(2.0) / m);
  }
  std::sort(rel.begin(), rel.end());
  const double p999 = rel.empty() ? 0.0 : rel[std::size_t(0.999 * double(rel.size() - 1))];
  return {std::sqrt(d2 / 2 / m2), p999};
}

TEST(Ellipsoidal, OneSamplePassSplitsSamplesAcrossPairsAndKeepsTheMean) {
  // At samples: 1 the pairs above the scan's mean get up to 4 samples per bin, split over their
  // bins by deviation; the others keep one per bin (until sampler revision 12 every pair did).
  // On the 1.2 m scan of the test below: the means are those of the uniform pass at a central
  // point (given more) and a corner (one per bin), and the capture's seed-pair error is lower
  // (measured: 4.8 % against 10.4 %; the full-size bunny 6.3 % against 9.7 %).
  const auto wide = [](const std::string& keys) {
    std::string text = low_res_bunny(8, "method: ellipsoidal, samples: 1" + keys, 320);
    const std::string narrow = "extent: [0.6, 0.6]";
    text.replace(text.find(narrow), narrow.size(), "extent: [1.2, 1.2]");
    return parse(text, ELLIPSIS_SOURCE_DIR);
  };
  const RenderConfig split = wide(""), uniform = wide(", allocation: uniform");
  for (int point : {27, 0}) {
    // At exactly one sample (replicate varies the count unless told not to).
    const BinStats a = replicate(split, 48, point, false), b = replicate(uniform, 48, point, false);
    expect_same_mean(a, b, "one sample, point " + std::to_string(point));
  }
  const SeedPairError e_split = seed_pair_error(split), e_uniform = seed_pair_error(uniform);
  std::printf("one sample: seed-pair rel L2 split %.4f, uniform %.4f\n", e_split.rel_l2,
              e_uniform.rel_l2);
  EXPECT_LT(e_split.rel_l2, 0.85 * e_uniform.rel_l2);
}

// The low-resolution bunny's means bin by bin (two scan points, 24 renders of 2 samples each)
// with render.<key> at `on` and at `off`, confocal and with a laser apart from the sensor.
void expect_key_keeps_the_mean(const std::string& key, const std::string& on,
                               const std::string& off) {
  for (const std::string capture : {"",
                                    "capture: {mode: single, grid: [6, 6], extent: [0.6, 0.6],"
                                    " laser_position: [0.2, 0.1, 0]}\n"}) {
    const auto config = [&](const std::string& value) {
      std::string text = low_res_bunny(6, "method: ellipsoidal, samples: 2, " + key + ": " + value);
      if (!capture.empty())
        text.replace(text.find("capture:"), text.find("time:") - text.find("capture:"), capture);
      return parse(text, ELLIPSIS_SOURCE_DIR);
    };
    const RenderConfig with = config(on), without = config(off);
    for (int point : {0, 14}) {
      const BinStats a = replicate(with, 24, point), b = replicate(without, 24, point);
      expect_same_mean(a, b, key + " " + capture + "point " + std::to_string(point));
    }
  }
}

// render.roulette (EllipsoidalConnection::set_roulette) only decides which of a scan point's
// least important triangles take part, and weighs the kept ones up by their keep probability:
// the means are those without it, at a share (roulette / samples = 2 x the mean importance)
// where most triangles are rouletted.
TEST(Ellipsoidal, RouletteKeepsTheMean) {
  expect_key_keeps_the_mean("roulette", "4", "0");
}

// render.strips (ellipsoidal_connection_strips.cpp) only changes how a strip triangle's point in
// its bin is drawn: the means are those of the tau-and-section sampler (with a laser apart from
// the sensor the strips' levels are found on spheroids).
TEST(Ellipsoidal, StripsKeepTheMean) {
  expect_key_keeps_the_mean("strips", "true", "false");
}

TEST(Ellipsoidal, AllocationAndVisibilityGuideReduceTheError) {
  // Seed-pair errors of the whole capture, with and without each strategy, at equal samples,
  // 16 x 16 scan, 5 mm bins. Measured (rel L2, tail; sampler revision 15): plain 3.16 % / 0.211,
  // guide 3.15 % / 0.206, proportional 1.49 % / 0.464, guide + proportional 1.42 % / 0.378, guide
  // + deviation (the default) 1.44 % / 0.338. Since closed solids' back faces are skipped (the
  // guide had mostly found those hidden), the guide is left with one part hiding another: at
  // uniform allocation it no longer gains (revision 9: 4.9 % -> 3.3 %), with an allocation 5 %
  // and a 19 % lighter tail (revision 12, with the guide's floor at 0.2 and the uniform share for
  // large triangles: 4 %; the exact-area weights of revision 14-15 brought it back). Deviation,
  // whose samples go as the estimated deviation to the power 0.85, gives an 11 % lighter tail
  // here for 1 % of rel L2 (on the full-size bunny 2 % at 8 samples, none at 16, for 20 %).
  // Revision 19 (the tent's fall with tau, its lowered peak and smaller uniform share): plain
  // 1.83 % / 0.208, guide 1.81 % / 0.204, proportional 1.00 % / 0.475, guide + proportional
  // 0.89 % / 0.458, guide + deviation 0.90 % / 0.293: with the better weights the guide's gain
  // at an allocation is in rel L2 (11 %) more than in the tail (4 %). Revision 25 (the strips,
  // whose samples vary less, and kSampleRelVariance 0.1): plain 1.51 % / 0.209, guide 1.49 % /
  // 0.203, proportional 0.88 % / 0.465, guide + proportional 0.75 % / 0.312, guide + deviation
  // 0.74 % / 0.296: the deviation allocation's tail 5 % lighter at the same rel L2. Revision 26
  // (the pick weights' bubble, closer to each triangle's area in a bin, which helps the uniform
  // allocation most): plain 1.26 % / 0.206, guide 1.23 % / 0.201, proportional 0.84 % / 0.470,
  // guide + proportional 0.74 % / 0.320, guide + deviation 0.67 % / 0.291. Revision 28 (the
  // measured rates' nodes at their kinks, which helps the uniform allocation most again): plain
  // 1.12 % / 0.206, guide 1.07 % / 0.201, proportional 0.81 % / 0.470, guide + proportional
  // 0.70 % / 0.344, guide + deviation 0.63 % / 0.291: proportional alone now 0.72x plain (the
  // bound was 0.7x until then; 0.75x). Revision 29 (the nearly level pieces on the measured
  // rates, again most for the uniform allocation): plain 1.02 % / 0.206, guide 0.98 % / 0.201,
  // proportional 0.78 % / 0.470, guide + proportional 0.66 % / 0.344, guide + deviation 0.60 % /
  // 0.292: proportional alone 0.76x plain (its bound 0.78x: as the heavy tails go, a uniform
  // allocation loses less), the default 0.59x (its bound stays 0.6x).
  // docs/rendering.md "Sample allocation" has the full-size numbers.
  auto config = [](const std::string& keys) {
    return parse(low_res_bunny(16, "method: ellipsoidal, samples: 8" + keys, 320),
                 ELLIPSIS_SOURCE_DIR);
  };
  const SeedPairError plain = seed_pair_error(config(", allocation: uniform, guide_rays: 0"));
  const SeedPairError guide = seed_pair_error(config(", allocation: uniform"));
  const SeedPairError prop = seed_pair_error(config(", allocation: proportional, guide_rays: 0"));
  const SeedPairError both_prop = seed_pair_error(config(", allocation: proportional"));
  const SeedPairError both = seed_pair_error(config(""));
  std::printf(
      "seed-pair rel L2 / tail: plain %.4f / %.3f, guide %.4f / %.3f, proportional %.4f / %.3f, "
      "guide + proportional %.4f / %.3f, guide + deviation %.4f / %.3f\n",
      plain.rel_l2, plain.p999, guide.rel_l2, guide.p999, prop.rel_l2, prop.p999, both_prop.rel_l2,
      both_prop.p999, both.rel_l2, both.p999);
  EXPECT_LT(guide.rel_l2, 1.05 * plain.rel_l2);
  EXPECT_LT(prop.rel_l2, 0.78 * plain.rel_l2);
  EXPECT_LT(both_prop.rel_l2, 0.95 * prop.rel_l2);
  EXPECT_LT(both_prop.p999, prop.p999);
  EXPECT_LT(both.rel_l2, 0.6 * plain.rel_l2);
  // The deviation allocation: a lighter tail for at most a few percent of rel L2.
  EXPECT_LT(both.p999, 0.97 * both_prop.p999);
  EXPECT_LT(both.rel_l2, 1.1 * both_prop.rel_l2);
}

TEST(Ellipsoidal, LargeTrianglesArePickedByTheirExactAreaInTheBin) {
  // Quads of two triangles far too large for the tent. Picked by their exact area in each bin
  // (area_below) times the integrand's fall from the centroid's tau, rather than the bin's share
  // of their range (measured seed-pair errors): a 0.3 m quad 0.3 m in front of the spot, whose
  // area crowds into the first bins of its range, 6.4 % at 2 samples (20.9 % by the share; 8.8 %
  // by the area alone), and a 0.6 m quad at 80 degrees, across which the integrand falls as the
  // area grows, 1.5 % at 4 samples (5.4 % by the share; 8.0 % by the area alone).
  // FinitePatchesAgainstQuadrature checks the mean.
  const RenderConfig facing = parse(quad_scene(V3(0.12, -0.07, 0.3), {0, 0, 0}, 0.3, 0.3, 0.7,
                                               "{bins: 160, bin_width: 0.004, start: 0.48}", 2));
  const RenderConfig grazing = parse(quad_scene(V3(0.1, 0.05, 0.55), {0, 80, 0}, 0.6, 0.4, 0.8,
                                                "{bins: 128, bin_width: 0.01, start: 0.5}", 4));
  const SeedPairError f = seed_pair_error(facing), g = seed_pair_error(grazing);
  std::printf("large triangles: seed-pair rel L2 facing %.4f, grazing %.4f\n", f.rel_l2, g.rel_l2);
  EXPECT_LT(f.rel_l2, 0.10);
  EXPECT_LT(g.rel_l2, 0.03);
}

TEST(Ellipsoidal, AllocationAndVisibilityGuideAcrossScanPointsLowerTheError) {
  // Samples across scan points by their estimated deviation (render.pair_allocation) on a scan
  // wide enough for the points' signals to differ (1.2 m, the bunny's signal norms then spread
  // ~20x): seed-pair rel L2 at equal samples. Measured: 1.87 % against 2.52 % with the same
  // share for every point when it was added (0.74x); with sampler revision 20 (the measured-rate
  // model's first piece ending at the lowest vertex) 0.766 % against 0.891 % (0.86x; below 0.85x
  // at revision 19).
  std::string text = low_res_bunny(16, "method: ellipsoidal, samples: 8", 320);
  const std::string narrow = "extent: [0.6, 0.6]";
  text.replace(text.find(narrow), narrow.size(), "extent: [1.2, 1.2]");
  const RenderConfig by_point = parse(text, ELLIPSIS_SOURCE_DIR);
  const RenderConfig same = parse(  // the render map's closing brace is the last one
      text.substr(0, text.rfind('}')) + ", pair_allocation: false}\n", ELLIPSIS_SOURCE_DIR);
  const SeedPairError a = seed_pair_error(by_point), b = seed_pair_error(same);
  std::printf("seed-pair rel L2: by scan point %.4f, same share %.4f\n", a.rel_l2, b.rel_l2);
  EXPECT_LT(a.rel_l2, 0.9 * b.rel_l2);
}

TEST(EllipsoidalHardCases, PatchPlaneThroughTheScanPointsNormalLine) {
  // Plane x = 0 contains s and its normal: cos_x = 0 on the whole patch, the signal is zero
  // (up to cos(90 deg) = 6e-17 in the rotation, which leaves the plane 1e-17 m off s).
  const RenderConfig c = parse(quad_scene(V3(0, 0, 0.5), {0, 90, 0}, 0.4, 0.4, 0.8,
                                          "{bins: 100, bin_width: 0.01, start: 0.5}", 64));
  const RenderResult r = render(c, {});
  for (float v : r.capture.H) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_LT(std::abs(v), 1e-20f);
  }
  // Nearly grazing (1 mm off the normal line): against the reference.
  const V3 pos(0.001, 0, 0.5);
  const RenderConfig c2 = parse(
      quad_scene(pos, {0, 90, 0}, 0.4, 0.4, 0.8, "{bins: 100, bin_width: 0.01, start: 0.5}", 48));
  test::PatchReference ref_int{1.0, 0.8, 8192};
  const auto ref =
      ref_int.bins(V3::Zero(), test::quad_corners(pos, {0, 90, 0}, 0.4, 0.4), {}, 0.5, 0.01, 100);
  EXPECT_LT(compare(replicate(c2, 32), ref, "near grazing"), 0.02);
}

TEST(EllipsoidalHardCases, ScanPointUnderAPatchEdge) {
  const V3 pos(0.2, 0.0, 0.5);  // edge x = 0 right above s
  const RenderConfig c = parse(
      quad_scene(pos, {0, 0, 0}, 0.4, 0.4, 0.8, "{bins: 80, bin_width: 0.005, start: 0.98}", 48));
  test::PatchReference ref_int{1.0, 0.8, 8192};
  const auto ref =
      ref_int.bins(V3::Zero(), test::quad_corners(pos, {0, 0, 0}, 0.4, 0.4), {}, 0.98, 0.005, 80);
  EXPECT_LT(compare(replicate(c, 32), ref, "under edge"), 0.01);
}

TEST(EllipsoidalHardCases, TinyFarPatch) {
  // 1 mm square at 2 m: all of it lies in one 1 cm bin; value ~ f * area.
  const V3 pos(0.05, 0.0, 2.0);
  const RenderConfig c = parse(quad_scene(pos, {20, 10, 0}, 0.001, 0.001, 0.8,
                                          "{bins: 10, bin_width: 0.01, start: 3.96}", 64));
  test::PatchReference ref_int{1.0, 0.8, 4096};
  const auto ref = ref_int.bins(V3::Zero(), test::quad_corners(pos, {20, 10, 0}, 0.001, 0.001), {},
                                3.96, 0.01, 10);
  EXPECT_LT(compare(replicate(c, 16), ref, "tiny far"), 0.01);
}

TEST(EllipsoidalHardCases, HugeNearPatch) {
  // 100 m quad 5 cm from the wall: the infinite-plane formula for r up to 0.5 m.
  const RenderConfig c = parse(quad_scene(V3(0, 0, 0.05), {0, 0, 0}, 100, 100, 0.8,
                                          "{bins: 45, bin_width: 0.02, start: 0.1}", 64));
  const BinStats got = replicate(c, 16);
  std::vector<double> ref(45);
  const double k = (1 / std::numbers::pi) * (1 / std::numbers::pi) * (0.8 / std::numbers::pi);
  for (int b = 0; b < 45; ++b) {
    const double r0 = (0.1 + 0.02 * b) / 2, r1 = r0 + 0.01;
    ref[b] = k * std::numbers::pi * std::pow(0.05, 4) / 3 * (std::pow(r0, -6) - std::pow(r1, -6));
  }
  EXPECT_LT(compare(got, ref, "huge near"), 1e-3);
}

TEST(EllipsoidalHardCases, MeshWithSliversEqualsTheSquare) {
  // A 0.3 m square split into four triangles, one a sliver of aspect ~1e-6.
  const auto dir =
      std::filesystem::temp_directory_path() / ("ellipsis_sliver" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "sliver.obj") << "v 0 0 0\nv 0.3 0 0\nv 0.3 0.3 0\nv 0 0.3 0\nv 0.15 3e-7 0\n"
                                       "f 1 2 5\nf 1 5 4\nf 5 2 3\nf 5 3 4\n";
  const std::string time = "{bins: 80, bin_width: 0.005, start: 0.98}";
  const RenderConfig c = parse(
      "scene: {objects: [{shape: mesh, mesh: sliver.obj, position: [0.05, 0.02, 0.5]}]}\n"
      "capture: {grid: [1, 1], extent: [0.01, 0.01]}\ntime: " +
          time + "\nrender: {method: ellipsoidal, samples: 48}\nground_truth: {enabled: false}\n",
      dir);
  test::PatchReference ref_int{1.0, 0.8, 8192};
  const auto ref =
      ref_int.bins(V3::Zero(), test::quad_corners(V3(0.05, 0.02, 0.5), {0, 0, 0}, 0.3, 0.3), {},
                   0.98, 0.005, 80);
  EXPECT_LT(compare(replicate(c, 32), ref, "slivers"), 0.01);
  std::filesystem::remove_all(dir);
}

TEST(Ellipsoidal, DeterministicAcrossThreadCounts) {
  const RenderConfig c = parse(
      "scene: {objects: [{shape: sphere, size: 0.1, position: [0.05, 0, 0.5], tessellation: 2},"
      "{shape: quad, size: [0.5, 0.5], position: [0, 0, 0.9], rotation: [10, 0, 0]}]}\n"
      "capture: {grid: [6, 5]}\ntime: {bins: 128, bin_width: 0.02, start: 0.5}\n"
      "render: {method: ellipsoidal, samples: 16, seed: 4}\nground_truth: {enabled: false}\n");
  const RenderResult one = render(c, {1, false});
  const RenderResult two = render(c, {2, false});
  EXPECT_TRUE(one.capture.H == two.capture.H);
  double total = 0;
  for (float v : one.capture.H) total += v;
  EXPECT_GT(total, 0);
}

TEST(Ellipsoidal, VisibilityShortcutsMatchRays) {
  // A coplanar scene (two quads in one plane: no closed solid, no face skipped): the exact
  // shortcut must give what one occlusion ray per connection gives (same random numbers).
  const std::string scene =
      "scene: {objects: [{shape: quad, size: [0.3, 0.3], position: [0.1, 0, 0.6]}, "
      "{shape: quad, size: [0.2, 0.4], position: [-0.3, 0.1, 0.6]}]}\n"
      "capture: {grid: [3, 3]}\ntime: {bins: 128, bin_width: 0.01, start: 0.6}\n"
      "ground_truth: {enabled: false}\n";
  const RenderConfig fast = parse(scene + "render: {method: ellipsoidal, samples: 32}\n");
  const RenderConfig rays =
      parse(scene + "render: {method: ellipsoidal, samples: 32, visibility_shortcuts: false}\n");
  const auto a = render(fast, {}).capture.H, b = render(rays, {}).capture.H;
  double d2 = 0, r2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d2 += double(a[i] - b[i]) * (a[i] - b[i]);
    r2 += double(b[i]) * b[i];
  }
  ASSERT_GT(r2, 0);
  EXPECT_LT(std::sqrt(d2 / r2), 1e-4);
}

// The convex shortcut and the back-face rule (scene/closed_solids.h: a closed solid's faces with
// a wall spot behind them are skipped, their samples would all be occluded) change which
// triangles are sampled, so they are checked in the mean: per-bin z-tests against one occlusion
// ray per leg and nothing skipped (visibility_shortcuts: false), every pair of the capture.
// Without visibility the back faces do contribute: skipping them there would fail the check
// against visibility: false below.
void expect_shortcuts_keep_the_mean(const std::string& scene, int seeds, const std::string& what,
                                    const std::string& keys = "") {
  const std::string render = "render: {method: ellipsoidal, samples: 16" + keys;
  const RenderConfig fast = parse(scene + render + "}\n", ELLIPSIS_SOURCE_DIR);
  const RenderConfig rays =
      parse(scene + render + ", visibility_shortcuts: false}\n", ELLIPSIS_SOURCE_DIR);
  const std::vector<BinStats> a = test::replicate_pairs(fast, seeds),
                              b = test::replicate_pairs(rays, seeds);
  ASSERT_EQ(a.size(), b.size());
  // Without the rule, a bin where nearly every candidate is a hidden back face reaches its few
  // visible faces in rare picks, and all its seeds can miss them (0 where the rule gives 1e-6 of
  // the peak): bins below kRareShare of the peak get that much more standard error.
  constexpr double kRareShare = 1e-5;
  double peak = 0;
  for (const BinStats& s : b)
    peak = std::max(peak, *std::max_element(s.mean.begin(), s.mean.end()));
  for (std::size_t p = 0; p < a.size(); ++p)
    expect_same_mean(a[p], b[p], what + ", pair " + std::to_string(p), kRareShare * peak);
}

TEST(Ellipsoidal, ConvexShortcutAndBackFacesKeepTheMean) {
  for (const std::string objects :
       {"{shape: box, size: [0.3, 0.2, 0.25], position: [0.1, 0, 0.6], rotation: [20, 30, 0]}",
        "{shape: sphere, size: 0.2, position: [0, 0.1, 0.5], tessellation: 2}"}) {
    const std::string scene = "scene: {objects: [" + std::string(objects) +
                              "]}\ncapture: {grid: [2, 2]}\n"
                              "time: {bins: 256, bin_width: 0.005, start: 0.6}\n"
                              "ground_truth: {enabled: false}\n";
    // 24 seeds: with 12 (sampler revision 14) a sphere tail bin at 2e-3 of the peak reached
    // z = 5.01 on a rare pick (3.0e-7 against 4.8e-8; 12 other seeds agree at z < 5).
    expect_shortcuts_keep_the_mean(scene, 24, objects);
    // Occlusion matters here (the back faces are hidden): without it the capture differs.
    const RenderConfig none =
        parse(scene + "render: {method: ellipsoidal, samples: 16, visibility: false}\n");
    const RenderConfig fast = parse(scene + "render: {method: ellipsoidal, samples: 16}\n");
    const auto n = render(none, {}).capture.H, f = render(fast, {}).capture.H;
    double dn2 = 0, r2 = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      dn2 += double(n[i] - f[i]) * (n[i] - f[i]);
      r2 += double(f[i]) * f[i];
    }
    EXPECT_GT(std::sqrt(dn2 / r2), 0.1) << objects;
  }
}

TEST(Ellipsoidal, BackFacesOfTheBunnyKeepTheMean) {
  // The bunny is closed: about half its triangles face away from each wall spot. Confocal, and
  // exhaustive (l != s: a face is kept only with both spots in front of it); both also with the
  // two-level choice (cluster_above: 0), whose clusters are skipped whole by their normal cone.
  for (const std::string capture :
       {"capture: {grid: [2, 2], extent: [0.6, 0.6]}\n",
        "capture: {mode: exhaustive, grid: [2, 2], laser_grid: [1, 1], extent: [0.6, 0.6]}\n"}) {
    const std::string scene =
        "scene: {objects: [{shape: mesh, mesh: configs/meshes/bunny.obj, position: [0, 0, 0.7],"
        " rotation: [0, 180, 0], scale: 0.052}]}\n" +
        std::string(capture) +
        "time: {bins: 40, bin_width: 0.04, start: 0.9}\nground_truth: {enabled: false}\n";
    expect_shortcuts_keep_the_mean(scene, 12, capture);
    expect_shortcuts_keep_the_mean(scene, 12, "clusters, " + std::string(capture),
                                   ", cluster_above: 0");
  }
}

}  // namespace
}  // namespace ellipsis
