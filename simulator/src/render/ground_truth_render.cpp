#include "ellipsis/render/ground_truth_render.h"

#include "ellipsis/core/parallel.h"
#include "ellipsis/scene/embree_scene.h"
#include "ellipsis/scene/scene.h"

namespace ellipsis {

GroundTruth render_ground_truth(const Scene& scene, const EmbreeScene& rays,
                                std::array<int, 2> resolution, std::array<double, 2> extent) {
  GroundTruth gt;
  gt.nx = resolution[0];
  gt.ny = resolution[1];
  gt.extent_x = extent[0];
  gt.extent_y = extent[1];
  gt.depth.assign(std::size_t(gt.nx) * gt.ny, -1.0f);
  gt.normal.assign(std::size_t(gt.nx) * gt.ny * 3, 0.0f);
  parallel_for(std::size_t(gt.nx), [&](std::size_t ix) {
    for (int iy = 0; iy < gt.ny; ++iy) {
      const Vec3 origin(gt.x(int(ix)), gt.y(iy), 0.0);
      const RayHit hit = rays.intersect(origin, Vec3::UnitZ());
      if (!hit.hit) continue;
      const std::size_t i = ix * gt.ny + iy;
      Vec3 n = scene.triangle(hit.face).normal();
      if (n.z() > 0) n = -n;  // two-sided surfaces: report the side facing the wall
      // Depth in double against the hit triangle's plane (Embree's t is single precision).
      const Vec3 p0 = scene.vertices[scene.faces[hit.face][0]];
      const double depth = std::abs(n.z()) > 1e-12 ? n.dot(p0 - origin) / n.z() : hit.t;
      gt.depth[i] = float(depth > 0 ? depth : hit.t);
      for (int c = 0; c < 3; ++c) gt.normal[i * 3 + c] = float(n[c]);
    }
  });
  return gt;
}

}  // namespace ellipsis
