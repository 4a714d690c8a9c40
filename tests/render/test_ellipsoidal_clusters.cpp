// The ellipsoidal connection's two-level choice (render/ellipsoidal_connection.h, "Two-level
// choice"; docs/rendering.md, "Clusters"): the cut of the BVH, each cluster's area moments and
// normal cone against brute force, the estimate against the one-level choice per bin, and
// determinism.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "ellipsis/geometry/bvh.h"
#include "ellipsis/render/ellipsoidal_connection.h"
#include "ellipsis/render/renderer.h"
#include "ellipsis/render/visibility_guide.h"
#include "ellipsis/scene/closed_solids.h"
#include "ellipsis/scene/scene.h"
#include "render/transient_stats.h"

namespace ellipsis {
namespace {

using test::expect_same_mean;
using test::parse;
using test::replicate;

// A tessellated sphere (20 x 4^t triangles) half hidden behind a quad, 2 x 2 scan.
std::string sphere_scene(int tessellation, const std::string& render_keys, int grid = 2) {
  return "scene: {objects: [{shape: sphere, size: [0.15], tessellation: " +
         std::to_string(tessellation) +
         ", position: [0, 0, 0.6]}, {shape: quad, size: [0.1, 0.1], position: [-0.08, 0, 0.35]}]}\n"
         "capture: {grid: [" +
         std::to_string(grid) + ", " + std::to_string(grid) +
         "], extent: [0.6, 0.6]}\n"
         "time: {bins: 48, bin_width: 0.01, start: 0.8}\nground_truth: {enabled: false}\n"
         "render: {method: ellipsoidal, " +
         render_keys + "}\n";
}

TEST(EllipsoidalClusters, CutCoversEveryTriangleOnceWithItsAreaMoments) {
  const RenderConfig c = parse(sphere_scene(4, "samples: 1"));
  const Scene scene = build_scene(c);
  const PathLengthBvh bvh = PathLengthBvh::from_mesh(scene.vertices, scene.faces);
  const ConnectionMesh mesh(bvh);
  ASSERT_GT(mesh.clusters.size(), bvh.size() / ConnectionMesh::kClusterTriangles);
  std::uint32_t next = 0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const ConnectionMesh::Cluster& cl : mesh.clusters) {
    ASSERT_EQ(cl.slot_begin, next);  // consecutive, in leaf order
    ASSERT_GT(cl.slot_end, cl.slot_begin);
    ASSERT_LE(cl.slot_end - cl.slot_begin, ConnectionMesh::kClusterTriangles);
    next = cl.slot_end;
    double area = 0, largest = 0;
    for (std::uint32_t s = cl.slot_begin; s < cl.slot_end; ++s) {
      const double a = mesh.area[bvh.order()[s]];
      area += a;
      largest = std::max(largest, a);
      const Box3 tb = Box3::of(bvh.slot_triangle(s));  // inside the cluster's box
      ASSERT_TRUE((tb.lo.array() >= cl.box.lo.array()).all());
      ASSERT_TRUE((tb.hi.array() <= cl.box.hi.array()).all());
    }
    EXPECT_NEAR(cl.area, area, 1e-15);
    EXPECT_EQ(mesh.area[cl.representative], largest);
    // The normal cone holds every normal, and is no wider than the widest of them.
    EXPECT_NEAR(cl.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(cl.cone_cos * cl.cone_cos + cl.cone_sin * cl.cone_sin, 1.0, 1e-12);
    double lowest = 1.0;
    for (std::uint32_t s = cl.slot_begin; s < cl.slot_end; ++s)
      lowest = std::min(lowest, cl.normal.dot(bvh.slot_triangle(s).normal()));
    EXPECT_NEAR(lowest, cl.cone_cos, 1e-12);
    EXPECT_GT(cl.cone_cos, 0.5);  // a sphere's 16 neighbouring facets bend by far less than 60 deg
    // The normal moment against the sum it stands for: a^T M b = sum area (n.a)(n.b).
    for (int k = 0; k < 2; ++k) {
      const Vec3 a = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
      const Vec3 b = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
      double sum = 0.0;
      for (std::uint32_t s = cl.slot_begin; s < cl.slot_end; ++s) {
        const Vec3 n = bvh.slot_triangle(s).normal();
        sum += mesh.area[bvh.order()[s]] * n.dot(a) * n.dot(b);
      }
      EXPECT_NEAR(a.dot(cl.normal_moment.cast<double>() * b), sum, 1e-6 * cl.area);  // floats
    }
    // The cosine-weighted offset of the path length's mean against the sum it approximates,
    // sum area (n.a)(n.b) grad.(g - centroid) / sum area (n.a)(n.b) over its triangles (centroids
    // g): the first-order form plus the term it drops, sum area (n.a - normal.a)(n.b - normal.b)
    // grad.(g - centroid) / the same sum, is that sum exactly (up to the moments' floats).
    for (int k = 0; k < 4; ++k) {
      const Vec3 a =
          (cl.normal + 0.6 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5)).normalized();
      const Vec3 b =
          (cl.normal + 0.6 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5)).normalized();
      const Vec3 grad = a + b;
      double num = 0.0, dropped = 0.0, reach = 0.0;
      for (std::uint32_t s = cl.slot_begin; s < cl.slot_end; ++s) {
        const Triangle& t = bvh.slot_triangle(s);
        const Vec3 n = t.normal(), d = t.centroid() - cl.centroid, dn = n - cl.normal;
        const double at = mesh.area[bvh.order()[s]];
        num += at * n.dot(a) * n.dot(b) * grad.dot(d);
        dropped += at * dn.dot(a) * dn.dot(b) * grad.dot(d);
        reach = std::max(reach, d.norm());
      }
      const double weight = a.dot(cl.normal_moment.cast<double>() * b);
      ASSERT_GT(weight, 0.0);
      const double offset = cl.cosine_weighted_offset(grad, a, b);
      EXPECT_NEAR(offset + dropped / weight, num / weight, 1e-6 * grad.norm() * reach);
      EXPECT_LE(std::abs(dropped), 0.1 * std::abs(num));  // the first order is most of it
    }
  }
  EXPECT_EQ(next, bvh.size());
  // The axis is the area-weighted mean normal: for a flat quad, the quad's normal, cone 0.
  {
    const RenderConfig q = parse(
        "scene: {objects: [{shape: quad, size: [0.2, 0.2], position: [0, 0, 0.5]}]}\n"
        "render: {method: ellipsoidal, samples: 1}\n");
    const Scene qs = build_scene(q);
    const PathLengthBvh qb = PathLengthBvh::from_mesh(qs.vertices, qs.faces);
    const ConnectionMesh qm(qb);
    ASSERT_EQ(qm.clusters.size(), 1u);
    EXPECT_NEAR(std::abs(qm.clusters[0].normal.z()), 1.0, 1e-12);
    EXPECT_NEAR(qm.clusters[0].cone_cos, 1.0, 1e-12);
    // One normal: the cosines' product is the same everywhere, so the mean does not move.
    const Vec3 a = Vec3(0.3, -0.2, 1.0).normalized(), b = Vec3(-0.4, 0.1, 1.0).normalized();
    EXPECT_NEAR(qm.clusters[0].cosine_weighted_offset(a + b, a, b), 0.0, 1e-7);
  }
  // Centroid and covariance of one cluster's area against area-uniform random points.
  const ConnectionMesh::Cluster& cl = mesh.clusters[mesh.clusters.size() / 2];
  std::vector<double> cdf;
  for (std::uint32_t s = cl.slot_begin; s < cl.slot_end; ++s)
    cdf.push_back((cdf.empty() ? 0.0 : cdf.back()) + mesh.area[bvh.order()[s]]);
  const int n = 400000;
  Vec3 mean = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double pick = u(rng) * cdf.back();
    const std::size_t t = std::size_t(std::lower_bound(cdf.begin(), cdf.end(), pick) - cdf.begin());
    const Triangle& tri = bvh.slot_triangle(cl.slot_begin + std::uint32_t(t));
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 x = tri.p0 + a * (tri.p1 - tri.p0) + b * (tri.p2 - tri.p0);
    mean += x / n;
    second += (x - cl.centroid) * (x - cl.centroid).transpose() / n;
  }
  const double scale = cl.spread.trace();
  ASSERT_GT(scale, 0.0);
  EXPECT_LT((mean - cl.centroid).norm(), 0.01 * std::sqrt(scale));
  EXPECT_LT((second - cl.spread.cast<double>()).norm(), 0.01 * scale);  // ~1/sqrt(n) of it
}

// The two-level choice only moves the samples: per bin, the same mean as the one-level choice
// (40 seeds each; tessellation 5, 20480 triangles; cluster_above 0 forces it). 40, not 16: the
// two-level estimate of point 0's bin 3 is bimodal (a stratum that picks a cluster or not: 15
// of 48 seeds at 4.6e-5, 33 at 5.35e-5, mean 5.12e-5 +- 0.05 against the one-level 5.195e-5 +-
// 0.01), and 16 seeds that drew the high mode 15 times gave z = 9 on a spread they understate.
// Also with a guide budget too small for a guide per triangle (20,000 rays: not even the four
// corners for 20,480 triangles), where the triangles take their cluster's guide weights.
TEST(EllipsoidalClusters, AgreeWithTheOneLevelChoicePerBin) {
  const RenderConfig two = parse(sphere_scene(5, "samples: 16, cluster_above: 0"));
  const RenderConfig by_cluster =
      parse(sphere_scene(5, "samples: 16, cluster_above: 0, guide_rays: 20000"));
  const RenderConfig one = parse(sphere_scene(5, "samples: 16, cluster_above: 1000000000"));
  SpotGrid two_by_two;
  two_by_two.nx = two_by_two.ny = 2;
  ASSERT_EQ(VisibilityGuide::anchors(two_by_two, 20480, 20000), 0u);  // so: the clusters' weights
  for (int point : {0, 3}) {
    const test::BinStats a = replicate(two, 40, point), b = replicate(one, 40, point);
    expect_same_mean(a, b, "point " + std::to_string(point));
    expect_same_mean(replicate(by_cluster, 40, point), b,
                     "cluster guide weights, point " + std::to_string(point));
  }
}

// Culling::BackFaces skips a whole cluster by its normal cone and box: only clusters all of whose
// triangles have a focus behind their plane (checked triangle by triangle), and many of them on a
// closed sphere (about half its clusters face away from a wall spot).
TEST(EllipsoidalClusters, BackFacingClustersAreSkippedOnlyWhenAllTheirFacesAre) {
  const Scene scene = build_scene(parse(sphere_scene(4, "samples: 1")));
  const PathLengthBvh bvh = PathLengthBvh::from_mesh(scene.vertices, scene.faces);
  const ConnectionMesh mesh(bvh, closed_solid_sides(scene));
  EllipsoidalConnection conn(mesh);
  const auto none = [](std::uint32_t) { return TriangleImportance{}; };
  for (const auto& [f1, f2] : {std::pair{Vec3(0, 0, 0), Vec3(0, 0, 0)},
                               std::pair{Vec3(-0.3, 0.3, 0), Vec3(0.3, -0.1, 0)}}) {
    std::vector<std::uint32_t> all, kept;
    for (std::size_t i = 0, n = conn.query_clusters(f1, f2, 0.0, 0.01, 0, 399, Culling::None, none);
         i < n; ++i)
      all.push_back(conn.cluster(i));
    for (std::size_t i = 0,
                     n = conn.query_clusters(f1, f2, 0.0, 0.01, 0, 399, Culling::BackFaces, none);
         i < n; ++i)
      kept.push_back(conn.cluster(i));
    std::size_t skipped = 0;
    for (const std::uint32_t c : all) {
      if (std::find(kept.begin(), kept.end(), c) != kept.end()) continue;
      ++skipped;
      const ConnectionMesh::Cluster& cl = mesh.clusters[c];
      for (std::uint32_t slot = cl.slot_begin; slot < cl.slot_end; ++slot) {
        const Triangle& t = bvh.slot_triangle(slot);
        const double h1 = mesh.slot_side[slot] * t.normal().dot(f1 - t.p0);
        const double h2 = mesh.slot_side[slot] * t.normal().dot(f2 - t.p0);
        EXPECT_TRUE(h1 < 0 || h2 < 0) << "cluster " << c << " slot " << slot;
      }
    }
    EXPECT_EQ(kept.size() + skipped, all.size());
    EXPECT_GT(skipped, all.size() / 4) << "of " << all.size();
  }
}

TEST(EllipsoidalClusters, DeterministicAcrossThreadCounts) {
  const RenderConfig c = parse(sphere_scene(5, "samples: 4, cluster_above: 0", 4));
  const std::vector<float> h1 = render(c, {1, false}).capture.H;
  for (int threads : {2, 3}) EXPECT_TRUE(render(c, {threads, false}).capture.H == h1) << threads;
  RenderConfig other = c;
  other.render.seed = 7;
  EXPECT_FALSE(render(other, {2, false}).capture.H == h1);
}

}  // namespace
}  // namespace ellipsis
