// The batched occlusion rays of a scan point (render/visibility_batch.h): the same sums, bit for
// bit, as testing each sample's legs with EmbreeScene::visible as it is drawn, with one leg and
// with two, across a batch resolved early (at its capacity) and late, traced in order as single
// rays and along the Morton curve as packets.
#include <gtest/gtest.h>

#include <random>
#include <utility>
#include <vector>

#include "ellipsis/render/visibility_batch.h"
#include "ellipsis/scene/scene.h"
#include "render/transient_stats.h"

namespace ellipsis {
namespace {

TEST(VisibilityBatch, SumsAreThoseOfOneRayAtATime) {
  const Scene scene = build_scene(test::parse(
      "scene: {objects: [{shape: mesh, mesh: configs/meshes/bunny.obj, position: [0, 0, 0.7],"
      " scale: 0.052}]}\n",
      ELLIPSIS_SOURCE_DIR));
  const EmbreeScene rays(scene);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3 l(-0.2, 0.1, 0.0), s(0.15, -0.05, 0.0);
  for (const auto& [one_leg, coherent] :
       {std::pair{true, false}, {false, false}, {true, true}, {false, true}}) {
    const Vec3& from_l = one_leg ? s : l;
    constexpr int kBins = 7;
    std::vector<double> want(kBins, 0.0), got(kBins, 0.0);
    VisibilityBatch batch;
    batch.set_coherent(coherent);
    int hidden = 0;
    const int n = int(2.5 * VisibilityBatch::kCapacity);  // two full batches and a remainder
    for (int i = 0; i < n; ++i) {
      const Triangle t = scene.triangle(rng() % scene.triangle_count());
      const double a = u(rng), b = u(rng) * (1.0 - a);
      const Vec3 x = t.p0 + a * (t.p1 - t.p0) + b * (t.p2 - t.p0);
      const int bin = i * kBins / n;  // in order, as a pair's bins are
      const double value = u(rng);
      if (rays.visible(s, x) && (one_leg || rays.visible(from_l, x)))
        want[bin] += value;
      else
        ++hidden;
      if (batch.add(bin, x, value)) batch.resolve(rays, from_l, s, one_leg, got.data());
    }
    batch.resolve(rays, from_l, s, one_leg, got.data());
    EXPECT_EQ(got, want) << one_leg << " " << coherent;
    EXPECT_GT(hidden, n / 5) << "the scene hides a good share of the points";
  }
}

}  // namespace
}  // namespace ellipsis
