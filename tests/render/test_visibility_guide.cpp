// The visibility guide: anchor lattice stride from the ray budget, exact bits at anchors,
// bilinear interpolation between them, near-visibility from the next anchors out, the floor,
// large triangles left alone, "no guide" cases, and a subset's weights bit for bit.
#include <gtest/gtest.h>

#include <algorithm>

#include "ellipsis/render/capture_geometry.h"
#include "ellipsis/render/visibility_guide.h"
#include "ellipsis/scene/embree_scene.h"
#include "ellipsis/scene/scene.h"

namespace ellipsis {
namespace {

struct GuideScene {
  RenderConfig config;
  Scene scene;
  CaptureGeometry geometry;
  std::vector<Vec3> centroids;
  std::vector<double> diameters;
};

GuideScene load_guide_scene(const std::string& text) {
  auto doc = ConfigDocument::load_string(text, "test.yaml");
  GuideScene s;
  s.config = parse_render_config(ConfigNode::root(doc));
  s.scene = build_scene(s.config);
  s.geometry = make_capture_geometry(s.config);
  for (std::size_t f = 0; f < s.scene.triangle_count(); ++f) {
    s.centroids.push_back(s.scene.triangle(f).centroid());
    s.diameters.push_back(s.scene.triangle(f).diameter());
  }
  return s;
}

// A 0.2 m quad at z = 0.6 (triangles 0, 1) and, in front of it at z = 0.3, a 0.1 m quad
// (triangles 2, 3) whose shadow from a scan point s = (x, 0, 0) covers the back quad's centroids
// at (+-0.033, -+0.033, 0.6) only when s is near x = 0.
const char* kScene =
    "scene: {objects: [{shape: quad, size: [0.2, 0.2], position: [0, 0, 0.6]},"
    "{shape: quad, size: [0.1, 0.1], position: [0, 0, 0.3]}]}\n"
    "capture: {grid: [9, 1], extent: [1.6, 0.01]}\n"
    "time: {bins: 8, bin_width: 0.1, start: 0.5}\nground_truth: {enabled: false}\n";

TEST(VisibilityGuide, StrideFollowsTheRayBudget) {
  const GuideScene s = load_guide_scene(kScene);
  ASSERT_EQ(s.centroids.size(), 4u);
  const EmbreeScene rays(s.scene);
  // 9 x 1 points: stride 1 needs 9 anchors x 4 triangles = 36 rays.
  EXPECT_EQ(VisibilityGuide(rays, s.geometry.sensors, s.centroids, s.diameters, 36).stride(), 1);
  // 35 rays: stride 2 (anchors 0, 2, 4, 6, 8: 20 rays).
  EXPECT_EQ(VisibilityGuide(rays, s.geometry.sensors, s.centroids, s.diameters, 35).stride(), 2);
  // Even 2 anchors (8 rays) exceed 4 x 1: no guide, weight 1 everywhere.
  const VisibilityGuide none(rays, s.geometry.sensors, s.centroids, s.diameters, 1);
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(none.weight(4, 0), 1.0);
  EXPECT_TRUE(VisibilityGuide(rays, s.geometry.sensors, s.centroids, s.diameters, 0).empty());
  // The anchors a budget gives, without tracing: the same lattices.
  EXPECT_EQ(VisibilityGuide::anchors(s.geometry.sensors, 4, 36), 9u);
  EXPECT_EQ(VisibilityGuide::anchors(s.geometry.sensors, 4, 35), 5u);
  EXPECT_EQ(VisibilityGuide::anchors(s.geometry.sensors, 4, 1), 0u);
  EXPECT_EQ(VisibilityGuide::anchors(s.geometry.sensors, 4, 0), 0u);
  // The 940,544-triangle bunny's 16 x 16 scan at the default 1.5e6 rays: the four corners only
  // (which is why a clustered mesh's triangles then take their cluster's weights).
  SpotGrid grid;
  grid.nx = grid.ny = 16;
  EXPECT_EQ(VisibilityGuide::anchors(grid, 940544, 1.5e6), 4u);
  EXPECT_EQ(VisibilityGuide::anchors(grid, 940544 / 16, 3.5 * 1.5e6), 81u);
}

TEST(VisibilityGuide, ExactAtAnchorsAndBilinearBetween) {
  const GuideScene s = load_guide_scene(kScene);
  const EmbreeScene rays(s.scene);
  // These quads are large against their distance, so the guide ignores them...
  const VisibilityGuide large(rays, s.geometry.sensors, s.centroids, s.diameters, 1e6);
  for (std::size_t p = 0; p < s.geometry.sensors.size(); ++p)
    for (std::uint32_t f = 0; f < 4; ++f) EXPECT_EQ(large.weight(p, f), 1.0);
  // ...unless told they are points.
  const std::vector<double> points(4, 0.0);
  const VisibilityGuide all(rays, s.geometry.sensors, s.centroids, points,
                            1e6);  // every point an anchor
  ASSERT_EQ(all.stride(), 1);
  // Every spot is an anchor: its own bit, or where hidden kNearVisible if an anchor of its
  // 4 x 4 block (here spots x0 - 1 .. x0 + 2, x0 = the spot's interval) sees the centroid.
  const auto seen = [&](long p, std::uint32_t f) {
    return rays.visible(s.geometry.sensors.spots[std::size_t(p)].p, s.centroids[f]);
  };
  const long n = long(s.geometry.sensors.size());
  for (long p = 0; p < n; ++p)
    for (std::uint32_t f = 0; f < 4; ++f) {
      const long x0 = std::min(p, n - 2);
      bool near = false;
      for (long q = std::max(0L, x0 - 1); q <= std::min(n - 1, x0 + 2); ++q) near |= seen(q, f);
      const double want = seen(p, f) ? 1.0
                          : near     ? VisibilityGuide::kNearVisible
                                     : VisibilityGuide::kFloor;
      EXPECT_EQ(all.weight(std::size_t(p), f), want) << p << " " << f;
    }
  // The front quad is seen from everywhere; the back quad's centroids are hidden from the
  // central scan point (x = 0) and seen from the outer ones (x = +-0.71).
  for (std::uint32_t f = 2; f < 4; ++f) EXPECT_EQ(all.weight(0, f), 1.0);
  EXPECT_FALSE(seen(4, 0));
  EXPECT_EQ(all.weight(4, 0), VisibilityGuide::kNearVisible);  // seen from spots 3 and 5
  EXPECT_EQ(all.weight(0, 0), 1.0);
  // Stride 2: point 3 lies halfway between anchors 2 and 4, so its weight is their mean.
  const VisibilityGuide half(rays, s.geometry.sensors, s.centroids, points, 20);
  ASSERT_EQ(half.stride(), 2);
  for (std::uint32_t f = 0; f < 4; ++f) {
    const double b2 = rays.visible(s.geometry.sensors.spots[2].p, s.centroids[f]) ? 1 : 0;
    const double b4 = rays.visible(s.geometry.sensors.spots[4].p, s.centroids[f]) ? 1 : 0;
    // The block of point 3 (interval [2, 4]) holds anchors 0, 2, 4, 6; 0.5 * (b2 + b4) is 0,
    // 0.5 or 1, so near-visibility only lifts a 0.
    bool near = false;
    for (int q : {0, 2, 4, 6}) near |= seen(q, f);
    const double bilinear = 0.5 * (b2 + b4);
    const double want = bilinear > 0.0 ? bilinear
                        : near         ? VisibilityGuide::kNearVisible
                                       : VisibilityGuide::kFloor;
    EXPECT_DOUBLE_EQ(half.weight(3, f), want) << f;
    EXPECT_EQ(half.weight(4, f), all.weight(4, f)) << f;
  }
}

TEST(VisibilityGuide, SubsetHasTheSameWeightsInItsOrder) {
  const GuideScene s = load_guide_scene(kScene);
  const EmbreeScene rays(s.scene);
  const std::vector<double> points(4, 0.0);
  for (double budget : {1e6, 20.0}) {  // stride 1 and 2 (interpolated cells)
    const VisibilityGuide g(rays, s.geometry.sensors, s.centroids, points, budget);
    const std::vector<std::uint32_t> ids{3, 0, 0, 2};
    const VisibilityGuide sub = g.subset(ids);
    EXPECT_EQ(sub.stride(), g.stride());
    for (std::size_t p = 0; p < s.geometry.sensors.size(); ++p)
      for (std::size_t j = 0; j < ids.size(); ++j)
        EXPECT_EQ(sub.weight(p, std::uint32_t(j)), g.weight(p, ids[j])) << p << " " << j;
  }
  EXPECT_TRUE(VisibilityGuide().subset({0, 1}).empty());  // no guide: none in the subset either
}

}  // namespace
}  // namespace ellipsis
