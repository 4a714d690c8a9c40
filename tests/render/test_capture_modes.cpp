// Non-confocal captures (single laser spot, exhaustive) against an independent quadrature
// (tests/render/pair_patch_reference.h), and the identities between the modes: reciprocity,
// exhaustive with one laser spot = single, the exhaustive entries with l = s = confocal, the
// two estimators on the bunny, hard geometric cases, determinism. Statistical bounds as in
// test_ellipsoidal.cpp: per-bin |z| < 5 against the spread of independent seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/pair_patch_reference.h"
#include "render/transient_stats.h"

namespace ellipsis {
namespace {

using test::BinStats;
using test::compare;
using test::expect_same_mean;
using test::parse;
using test::replicate_pairs;
using test::V3;

std::string vec3(const V3& v) {
  char b[128];
  std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", v.x(), v.y(), v.z());
  return b;
}

std::string quad(const V3& p, const std::array<double, 3>& rot, double w, double h, double albedo) {
  char b[512];
  std::snprintf(b, sizeof b,
                "{shape: quad, size: [%.17g, %.17g], position: %s, rotation: [%.17g, %.17g, "
                "%.17g], albedo: %.17g}",
                w, h, vec3(p).c_str(), rot[0], rot[1], rot[2], albedo);
  return b;
}

// Bins covering the path lengths of `polygon` for every (l, s) in `pairs`, with a margin.
struct Window {
  double t0, dt;
  int bins;
};
Window window_of(const std::vector<V3>& polygon, const std::vector<std::pair<V3, V3>>& pairs,
                 int bins) {
  double lo = 1e300, hi = 0;
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j <= 60; ++j) {
      const double a = i / 60.0, b = j / 60.0;
      const V3 x = polygon[0] + a * (polygon[1] - polygon[0]) + b * (polygon[3] - polygon[0]);
      for (const auto& [l, s] : pairs) {
        const double L = (x - l).norm() + (x - s).norm();
        lo = std::min(lo, L);
        hi = std::max(hi, L);
      }
    }
  const double dt = (hi - lo) / (bins - 8);
  return {lo - 4 * dt, dt, bins};
}

std::string time_of(const Window& w) {
  char b[128];
  std::snprintf(b, sizeof b, "{bins: %d, bin_width: %.17g, start: %.17g}", w.bins, w.dt, w.t0);
  return b;
}

std::string config(const std::string& objects, const std::string& capture, const Window& w,
                   const std::string& render) {
  return "scene: {objects: [" + objects + "]}\ncapture: " + capture + "\ntime: " + time_of(w) +
         "\nrender: " + render + "\nground_truth: {enabled: false}\n";
}

struct PatchCase {
  std::string name;
  V3 position;
  std::array<double, 3> rotation;
  double w, h;
};

// Single laser spot l = (-0.3, 0.1), one sensor spot at the origin: a parallel, a tilted, a
// grazing and an off-axis patch.
TEST(CaptureModes, SingleLaserPatchesAgainstQuadrature) {
  const V3 l(-0.3, 0.1, 0), s(0, 0, 0);
  const std::vector<PatchCase> cases = {
      {"parallel", V3(0.05, 0.02, 0.5), {0, 0, 0}, 0.3, 0.3},
      {"tilted", V3(0.1, -0.05, 0.6), {40, 20, 0}, 0.3, 0.3},
      {"grazing", V3(0.0, 0.0, 0.5), {0, 80, 0}, 0.3, 0.3},
      {"off-axis", V3(0.5, 0.4, 0.4), {0, 30, 0}, 0.2, 0.2},
  };
  for (const PatchCase& pc : cases) {
    const auto poly = test::quad_corners(pc.position, pc.rotation, pc.w, pc.h);
    const Window w = window_of(poly, {{l, s}}, 120);
    const RenderConfig c =
        parse(config(quad(pc.position, pc.rotation, pc.w, pc.h, 0.7),
                     "{mode: single, laser_spot: [-0.3, 0.1], grid: [1, 1], extent: [0.01, 0.01]}",
                     w, "{method: ellipsoidal, samples: 32}"));
    // 64 seeds: since large triangles are picked by their exact area in a bin (sampler revision
    // 14) the tilted patch's last bins, a corner of each triangle, get few samples and a skewed
    // spread; its bin 115 was 1.5 % high at z = 5.6 with 24 seeds and z = 7 with 40, and 400
    // seeds agree with the quadrature (revision 14: bins 110-115 within z = 1.7; revision 15,
    // whose weights also carry the integrand's fall: within z = 1.6).
    const BinStats got = replicate_pairs(c, 64)[0];
    const auto ref =
        test::PairPatchReference{1.0, 0.7, 8192}.bins(l, s, poly, {}, w.t0, w.dt, w.bins);
    const double rel = compare(got, ref, pc.name);
    EXPECT_LT(rel, 0.01) << pc.name;
    std::printf("single %s: relative L2 %.4f\n", pc.name.c_str(), rel);
  }
}

// The opaque rule: a patch whose plane separates l from s contributes nothing, though each spot
// alone sees it.
TEST(CaptureModes, PatchBetweenTheSpotsIsOpaque) {
  // The plane through (0.5, 0.4, 0.4) with normal (-0.5, 0, 0.87) has s = 0 behind it and
  // l = (-0.3, 0.1, 0) in front.
  const V3 pos(0.5, 0.4, 0.4);
  const auto poly = test::quad_corners(pos, {0, -30, 0}, 0.2, 0.2);
  const Window w = window_of(poly, {{V3(-0.3, 0.1, 0), V3(0, 0, 0)}}, 60);
  for (const std::string method : {"ellipsoidal", "pathtrace"}) {
    const std::string keys =
        "{method: " + method + ", samples: " + (method == "pathtrace" ? "100000" : "32") + "}";
    const std::string obj = quad(pos, {0, -30, 0}, 0.2, 0.2, 0.8);
    const Capture single =
        render(
            parse(config(
                obj, "{mode: single, laser_spot: [-0.3, 0.1], grid: [1, 1], extent: [0.01, 0.01]}",
                w, keys)),
            {})
            .capture;
    for (float v : single.H) EXPECT_EQ(v, 0.0f) << method;
    // Confocal from either spot: the patch is seen.
    const Capture confocal =
        render(parse(config(obj, "{grid: [1, 1], extent: [0.01, 0.01]}", w, keys)), {}).capture;
    double total = 0;
    for (float v : confocal.H) total += v;
    EXPECT_GT(total, 0) << method;
  }
}

// Every entry of an exhaustive capture (2 x 2 laser spots x 2 x 1 sensor spots) against the
// quadrature of its own pair.
TEST(CaptureModes, ExhaustiveEntriesAgainstQuadrature) {
  const V3 pos(0.05, 0.0, 0.55);
  const std::array<double, 3> rot{25, -15, 0};
  const auto poly = test::quad_corners(pos, rot, 0.35, 0.3);
  const std::string capture =
      "{mode: exhaustive, grid: [2, 1], extent: [0.6, 0.01], laser_grid: [2, 2], laser_extent: "
      "[0.8, 0.4]}";
  std::vector<std::pair<V3, V3>> pairs;
  for (double lx : {-0.2, 0.2})
    for (double ly : {-0.1, 0.1})
      for (double sx : {-0.15, 0.15}) pairs.push_back({V3(lx, ly, 0), V3(sx, 0, 0)});
  const Window w = window_of(poly, pairs, 100);
  const RenderConfig c = parse(
      config(quad(pos, rot, 0.35, 0.3, 0.8), capture, w, "{method: ellipsoidal, samples: 32}"));
  // 40 seeds: with 20, a tail bin came out 1.9 % low at z = 11 (its rare picks all missed; the
  // tent underweights a triangle where its section is born), and 200 seeds agree with the
  // quadrature there.
  const std::vector<BinStats> got = replicate_pairs(c, 40);
  ASSERT_EQ(got.size(), 8u);
  for (std::size_t p = 0; p < 8; ++p) {
    const auto ref = test::PairPatchReference{1.0, 0.8, 4096}.bins(pairs[p].first, pairs[p].second,
                                                                   poly, {}, w.t0, w.dt, w.bins);
    const double rel = compare(got[p], ref, "pair " + std::to_string(p));
    EXPECT_LT(rel, 0.01) << "pair " << p;
  }
}

// A small quad in front of a larger one: the back quad loses the union of the shadows seen
// from l and from s (either leg blocked), and both legs are traced.
TEST(CaptureModes, OccludedPatchLosesBothShadows) {
  const V3 l(-0.25, 0, 0), s(0.0, 0, 0);
  const auto back = test::quad_corners(V3(0, 0, 1.0), {0, 0, 0}, 0.6, 0.6);
  const auto front = test::quad_corners(V3(0, 0, 0.5), {0, 0, 0}, 0.1, 0.1);
  const Window w = window_of(back, {{l, s}}, 120);
  const RenderConfig c =
      parse(config(quad(V3(0, 0, 1.0), {0, 0, 0}, 0.6, 0.6, 0.8) + ", " +
                       quad(V3(0, 0, 0.5), {0, 0, 0}, 0.1, 0.1, 0.8),
                   "{mode: single, laser_spot: [-0.25, 0], grid: [1, 1], extent: [0.01, 0.01]}", w,
                   "{method: ellipsoidal, samples: 96}"));
  const test::PairPatchReference quadrature{1.0, 0.8, 8192};
  auto ref = quadrature.bins(l, s, back,
                             {test::cast_shadow(l, front, back), test::cast_shadow(s, front, back)},
                             w.t0, w.dt, w.bins);
  const auto front_ref = quadrature.bins(l, s, front, {}, w.t0, w.dt, w.bins);
  const auto lit = quadrature.bins(l, s, back, {}, w.t0, w.dt, w.bins);
  double lost = 0, total = 0;
  for (int k = 0; k < w.bins; ++k) {
    ref[k] += front_ref[k];
    lost += lit[k] - (ref[k] - front_ref[k]);
    total += lit[k];
  }
  EXPECT_GT(lost, 0.05 * total);  // the shadows matter
  const BinStats got = replicate_pairs(c, 24)[0];
  EXPECT_LT(compare(got, ref, "occluded"), 0.01);
}

// Helmholtz reciprocity of the Lambertian model: H(l = a, s = b) = H(l = b, s = a). An
// exhaustive capture whose laser grid is its sensor grid holds both.
TEST(CaptureModes, Reciprocity) {
  const std::string objects = quad(V3(0.1, 0, 0.6), {20, 30, 0}, 0.4, 0.3, 0.8) + ", " +
                              quad(V3(0.0, 0.05, 0.35), {0, 0, 10}, 0.12, 0.12, 0.6);
  const Window w{0.5, 0.02, 80};
  const RenderConfig c = parse(config(objects,
                                      "{mode: exhaustive, grid: [3, 1], extent: [0.9, 0.01], "
                                      "laser_grid: [3, 1], laser_extent: [0.9, 0.01]}",
                                      w, "{method: ellipsoidal, samples: 24}"));
  const std::vector<BinStats> got = replicate_pairs(c, 16);
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t b = a + 1; b < 3; ++b)
      expect_same_mean(got[a * 3 + b], got[b * 3 + a],
                       "pair " + std::to_string(a) + "-" + std::to_string(b));
}

// An exhaustive capture with one laser spot is the single capture with that spot: same pairs,
// same random streams, so the same numbers, for both estimators.
TEST(CaptureModes, ExhaustiveWithOneLaserSpotEqualsSingle) {
  const std::string objects =
      quad(V3(0.1, 0, 0.6), {20, 30, 0}, 0.4, 0.3, 0.8) + ", " +
      "{shape: sphere, size: 0.08, position: [0, 0.05, 0.35], tessellation: 1}";
  const Window w{0.5, 0.02, 80};
  for (const std::string method : {"ellipsoidal", "pathtrace"}) {
    const std::string keys = "{method: " + method +
                             ", samples: " + (method == "pathtrace" ? "2000" : "8") + ", seed: 3}";
    const RenderConfig single = parse(config(
        objects, "{mode: single, laser_spot: [0, 0], grid: [4, 3], extent: [0.6, 0.4]}", w, keys));
    const RenderConfig exhaustive =
        parse(config(objects,
                     "{mode: exhaustive, grid: [4, 3], extent: [0.6, 0.4], "
                     "laser_grid: [1, 1], laser_extent: [0.01, 0.01]}",
                     w, keys));
    const Capture a = render(single, {}).capture, b = render(exhaustive, {}).capture;
    EXPECT_EQ(a.mode, CaptureMode::Single);
    EXPECT_EQ(b.mode, CaptureMode::Exhaustive);
    ASSERT_EQ(a.H.size(), b.H.size());
    EXPECT_TRUE(a.H == b.H) << method;
    double total = 0;
    for (float v : a.H) total += v;
    EXPECT_GT(total, 0) << method;
  }
}

// The entries of an exhaustive capture whose laser spot is its sensor spot are the confocal
// capture's.
TEST(CaptureModes, ExhaustiveDiagonalEqualsConfocal) {
  const std::string objects = quad(V3(0.1, 0, 0.6), {20, 30, 0}, 0.4, 0.3, 0.8) + ", " +
                              quad(V3(0.0, 0.05, 0.35), {0, 0, 10}, 0.12, 0.12, 0.6);
  const Window w{0.5, 0.02, 80};
  const std::string keys = "{method: ellipsoidal, samples: 16}";
  const RenderConfig confocal =
      parse(config(objects, "{mode: confocal, grid: [3, 2], extent: [0.6, 0.4]}", w, keys));
  const RenderConfig exhaustive =
      parse(config(objects,
                   "{mode: exhaustive, grid: [3, 2], extent: [0.6, 0.4], "
                   "laser_grid: [3, 2], laser_extent: [0.6, 0.4]}",
                   w, keys));
  const std::vector<BinStats> a = replicate_pairs(confocal, 16),
                              b = replicate_pairs(exhaustive, 16);
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 36u);
  for (std::size_t p = 0; p < 6; ++p)
    expect_same_mean(a[p], b[p * 6 + p], "spot " + std::to_string(p));
}

std::string low_res_bunny(const std::string& capture, const std::string& render, int bins = 40) {
  char time[96];
  std::snprintf(time, sizeof time, "time: {bins: %d, bin_width: %.17g, start: 0.9}\n", bins,
                1.8 / bins);
  return "scene: {objects: [{shape: mesh, mesh: configs/meshes/bunny.obj, position: [0, 0, 0.7],"
         " rotation: [0, 180, 0], scale: 0.052}]}\ncapture: " +
         capture + "\n" + time + "ground_truth: {enabled: false}\nrender: " + render + "\n";
}

// The two estimators (independent: spheroid sections against rays from the laser spot) agree
// on the self-occluding bunny, single and exhaustive.
TEST(CaptureModes, EllipsoidalAgreesWithPathtraceOnTheBunny) {
  for (const std::string capture :
       {"{mode: single, laser_spot: [0.25, 0.1], grid: [2, 2], extent: [0.6, 0.6]}",
        "{mode: exhaustive, grid: [2, 1], extent: [0.6, 0.3], laser_grid: [2, 1], laser_extent: "
        "[0.5, 0.5]}"}) {
    const RenderConfig e =
        parse(low_res_bunny(capture, "{method: ellipsoidal, samples: 32}"), ELLIPSIS_SOURCE_DIR);
    const RenderConfig p =
        parse(low_res_bunny(capture, "{method: pathtrace, samples: 200000}"), ELLIPSIS_SOURCE_DIR);
    const std::vector<BinStats> a = replicate_pairs(e, 12), b = replicate_pairs(p, 8);
    ASSERT_EQ(a.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i)
      expect_same_mean(a[i], b[i], capture + " pair " + std::to_string(i));
  }
}

// The path tracer from a laser spot against the quadrature (coarse bins: its noise per bin
// falls only as 1 / sqrt(samples)).
TEST(CaptureModes, PathtraceSingleLaserAgainstQuadrature) {
  const V3 l(-0.2, 0.1, 0), s(0, 0, 0);
  const V3 pos(0.05, 0.0, 0.4);
  const std::array<double, 3> rot{20, 0, 0};
  const auto poly = test::quad_corners(pos, rot, 0.6, 0.6);
  const Window w = window_of(poly, {{l, s}}, 24);
  const RenderConfig c =
      parse(config(quad(pos, rot, 0.6, 0.6, 0.8),
                   "{mode: single, laser_spot: [-0.2, 0.1], grid: [1, 1], extent: [0.01, 0.01]}", w,
                   "{method: pathtrace, samples: 250000}"));
  const BinStats got = replicate_pairs(c, 16)[0];
  const auto ref =
      test::PairPatchReference{1.0, 0.8, 4096}.bins(l, s, poly, {}, w.t0, w.dt, w.bins);
  const double rel = compare(got, ref, "pathtrace single");
  EXPECT_LT(rel, 0.01);
  std::printf("pathtrace single: relative L2 %.4f\n", rel);
}

// Spots far apart with a patch just above the segment between them: the first bins' spheroids
// are needles (b << a). Spots at the corners of a wide scan. A patch across the spheroids'
// tips (a plane perpendicular to the focal axis, beyond a focus).
TEST(CaptureModesHardCases, NeedlesCornersAndTips) {
  struct Hard {
    std::string name, capture;
    V3 l, s, position;
    std::array<double, 3> rotation;
    double w, h;
    int samples;
  };
  const std::vector<Hard> cases = {
      {"needle",
       "{mode: single, laser_spot: [-0.45, 0], grid: [1, 1], extent: [0.01, 0.01]}",
       V3(-0.45, 0, 0),
       V3(0, 0, 0),
       V3(-0.2, 0.0, 0.03),
       {0, 0, 0},
       0.3,
       0.1,
       128},
      {"corners",
       "{mode: single, laser_spot: [-0.95, -0.95], grid: [1, 1], extent: [0.01, 0.01]}",
       V3(-0.95, -0.95, 0),
       V3(0, 0, 0),
       V3(0.1, 0.1, 0.5),
       {10, 10, 0},
       0.4,
       0.4,
       32},
      {"tip",
       "{mode: single, laser_spot: [-0.3, 0], grid: [1, 1], extent: [0.01, 0.01]}",
       V3(-0.3, 0, 0),
       V3(0, 0, 0),
       V3(0.25, 0.0, 0.152),
       {0, 90, 0},
       0.3,
       0.3,
       64},
  };
  for (const Hard& hc : cases) {
    const auto poly = test::quad_corners(hc.position, hc.rotation, hc.w, hc.h);
    const Window w = window_of(poly, {{hc.l, hc.s}}, 100);
    // The needle's sections are long thin ellipses whose measure varies strongly along them
    // (the angle is sampled uniformly): it needs more samples for the same error.
    const RenderConfig c =
        parse(config(quad(hc.position, hc.rotation, hc.w, hc.h, 0.8), hc.capture, w,
                     "{method: ellipsoidal, samples: " + std::to_string(hc.samples) + "}"));
    const BinStats got = replicate_pairs(c, 24)[0];
    const auto ref =
        test::PairPatchReference{1.0, 0.8, 8192}.bins(hc.l, hc.s, poly, {}, w.t0, w.dt, w.bins);
    const double rel = compare(got, ref, hc.name);
    EXPECT_LT(rel, 0.01) << hc.name;
    std::printf("hard case %s: relative L2 %.4f\n", hc.name.c_str(), rel);
  }
}

TEST(CaptureModes, DeterministicAcrossThreadCounts) {
  const std::string objects =
      "{shape: sphere, size: 0.1, position: [0.05, 0, 0.5], tessellation: 2}, " +
      quad(V3(0, 0, 0.9), {10, 0, 0}, 0.5, 0.5, 0.8);
  const Window w{0.5, 0.02, 96};
  for (const std::string capture :
       {"{mode: single, laser_spot: [0.2, -0.1], grid: [5, 4]}",
        "{mode: exhaustive, grid: [3, 2], laser_grid: [2, 2], laser_extent: [0.4, 0.4]}"})
    for (const std::string keys : {"{method: ellipsoidal, samples: 8, seed: 4}",
                                   "{method: pathtrace, samples: 400, seed: 4}"}) {
      const RenderConfig c = parse(config(objects, capture, w, keys));
      const RenderResult one = render(c, {1, false}), two = render(c, {2, false});
      EXPECT_TRUE(one.capture.H == two.capture.H) << capture << " " << keys;
      double total = 0;
      for (float v : one.capture.H) total += v;
      EXPECT_GT(total, 0) << capture << " " << keys;
    }
}

}  // namespace
}  // namespace ellipsis
