// Micro-benchmarks of the ellipsoidal connection's per-scan-point setup on the default bunny
// (configs/default.yaml: 3674 triangles, 512 bins of 5 mm): the culling query with the exact
// ranges, the tau models with the importance, and the candidates' pick weights (build). A
// 1-sample bunny render spends about half its time here (docs/bench.md, the profiles), so these
// are the numbers to watch when changing any of them. Items are the (triangle, bin) candidates.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "ellipsis/geometry/bvh.h"
#include "ellipsis/render/ellipsoidal_connection.h"
#include "ellipsis/scene/closed_solids.h"
#include "ellipsis/scene/render_config.h"
#include "ellipsis/scene/scene.h"

namespace ellipsis {
namespace {

struct BunnySetup {
  Scene scene;
  PathLengthBvh bvh;
  ConnectionMesh mesh;
  std::vector<Vec3> spots;  // confocal wall spots, a 4 x 4 spread over the default scan
  double t0, dt;
  int bins;

  explicit BunnySetup(const RenderConfig& config)
      : scene(build_scene(config)),
        bvh(PathLengthBvh::from_mesh(scene.vertices, scene.faces)),
        mesh(bvh, closed_solid_sides(scene)),
        t0(config.time.start),
        dt(config.time.bin_width),
        bins(config.time.bins) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) spots.emplace_back(-0.375 + 0.25 * i, -0.375 + 0.25 * j, 0.0);
  }
  static const BunnySetup& get() {
    static const BunnySetup s(default_render_config());
    return s;
  }
};

// The estimator's proxy in spirit: area over the squared path-length legs (cosines left out).
double importance(const ConnectionMesh& mesh, const Vec3& f, std::uint32_t slot) {
  const Triangle& t = mesh.bvh.slot_triangle(slot);
  const double r2 = ((t.p0 + t.p1 + t.p2) / 3.0 - f).squaredNorm();
  return mesh.slot_area[slot] / (r2 * r2);
}

// query + set_importance (tau models) + build, for one scan point per iteration.
void BM_ConnectionSetup(benchmark::State& state) {
  const BunnySetup& b = BunnySetup::get();
  EllipsoidalConnection conn(b.mesh);
  std::size_t spot = 0;
  long long candidates = 0;
  for (auto _ : state) {
    const Vec3& f = b.spots[spot];
    const std::size_t n = conn.query(f, f, b.t0, b.dt, 0, b.bins - 1, Culling::BackFaces);
    for (std::size_t i = 0; i < n; ++i) conn.set_importance(i, importance(b.mesh, f, conn.slot(i)));
    conn.build();
    benchmark::DoNotOptimize(conn.bin_weight(b.bins / 2));
    // The bins each triangle's exact range spans (the candidates build() made).
    for (std::size_t i = 0; i < n; ++i)
      candidates += static_cast<long long>(std::floor((conn.range(i).max - b.t0) / b.dt)) -
                    static_cast<long long>(std::floor((conn.range(i).min - b.t0) / b.dt)) + 1;
    spot = (spot + 1) % b.spots.size();
  }
  state.SetItemsProcessed(candidates);
}
BENCHMARK(BM_ConnectionSetup)->Unit(benchmark::kMicrosecond);

// The query alone (culling, exact ranges, the bins each triangle spans).
void BM_ConnectionQuery(benchmark::State& state) {
  const BunnySetup& b = BunnySetup::get();
  EllipsoidalConnection conn(b.mesh);
  std::size_t spot = 0;
  for (auto _ : state) {
    const Vec3& f = b.spots[spot];
    benchmark::DoNotOptimize(conn.query(f, f, b.t0, b.dt, 0, b.bins - 1, Culling::BackFaces));
    spot = (spot + 1) % b.spots.size();
  }
}
BENCHMARK(BM_ConnectionQuery)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ellipsis
