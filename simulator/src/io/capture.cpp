#include "ellipsis/io/capture.h"

namespace ellipsis {

void Capture::resize(int nx_, int ny_, int bins_) {
  nx = nx_;
  ny = ny_;
  bins = bins_;
  const std::size_t points = std::size_t(nx) * ny;
  H.assign(points * bins, 0.0f);
  grid_xyz.assign(points, Vec3::Zero());
  grid_normals.assign(points, Vec3(0, 0, 1));
}

void set_planar_grid(Capture& capture, double extent_x, double extent_y) {
  for (int ix = 0; ix < capture.nx; ++ix) {
    for (int iy = 0; iy < capture.ny; ++iy) {
      const double x = -extent_x / 2 + (ix + 0.5) * extent_x / capture.nx;
      const double y = -extent_y / 2 + (iy + 0.5) * extent_y / capture.ny;
      capture.grid_xyz[capture.point_index(ix, iy)] = Vec3(x, y, 0.0);
      capture.grid_normals[capture.point_index(ix, iy)] = Vec3(0, 0, 1);
    }
  }
}

}  // namespace ellipsis
