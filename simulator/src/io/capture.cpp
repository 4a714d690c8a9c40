#include "ellipsis/io/capture.h"

#include <fmt/format.h>

#include <algorithm>

#include "ellipsis/core/error.h"
#include "ellipsis/core/memory_budget.h"

namespace ellipsis {

const char* to_string(CaptureMode mode) {
  switch (mode) {
    case CaptureMode::Confocal:
      return "confocal";
    case CaptureMode::Single:
      return "single";
    case CaptureMode::Exhaustive:
      return "exhaustive";
  }
  return "?";
}

double Capture::device_legs(std::size_t p) const {
  const Vec3& s = grid_xyz[sensor_of_pair(p)];
  const Vec3& l = confocal() ? s : laser_grid_xyz[laser_of_pair(p)];
  return ellipsis::device_legs(laser_xyz, l, s, sensor_xyz);
}

void add_capture_arrays(MemoryEstimate& need, CaptureMode mode, long long laser_nx,
                        long long laser_ny, long long nx, long long ny, long long bins) {
  const auto u = [](long long v) { return std::uint64_t(std::max(0LL, v)); };
  const std::uint64_t grid = 2 * sizeof(Vec3);  // a position and a normal per spot
  need.add(fmt::format("sensor grid {} x {} (positions, normals)", nx, ny),
           buffer_bytes({u(nx), u(ny)}, grid));
  if (mode == CaptureMode::Exhaustive) {
    need.add(fmt::format("laser grid {} x {}", laser_nx, laser_ny),
             buffer_bytes({u(laser_nx), u(laser_ny)}, grid));
    need.add(fmt::format("H {} x {} x {} x {} x {} float32", laser_nx, laser_ny, nx, ny, bins),
             buffer_bytes({u(laser_nx), u(laser_ny), u(nx), u(ny), u(bins)}, sizeof(float)));
  } else {
    need.add(fmt::format("H {} x {} x {} float32", nx, ny, bins),
             buffer_bytes({u(nx), u(ny), u(bins)}, sizeof(float)));
  }
}

void Capture::resize(int nx_, int ny_, int bins_) {
  resize(CaptureMode::Confocal, nx_, ny_, nx_, ny_, bins_);
}

void Capture::resize(CaptureMode mode_, int laser_nx_, int laser_ny_, int nx_, int ny_, int bins_) {
  if (mode_ == CaptureMode::Confocal && (laser_nx_ != nx_ || laser_ny_ != ny_))
    throw RuntimeError("a confocal capture's laser grid is its sensor grid");
  if (mode_ == CaptureMode::Single && (laser_nx_ != 1 || laser_ny_ != 1))
    throw RuntimeError("a single-laser capture has a 1 x 1 laser grid");
  mode = mode_;
  nx = nx_;
  ny = ny_;
  laser_nx = laser_nx_;
  laser_ny = laser_ny_;
  bins = bins_;
  grid_xyz.assign(sensor_points(), Vec3::Zero());
  grid_normals.assign(sensor_points(), Vec3(0, 0, 1));
  laser_grid_xyz.assign(laser_points(), Vec3::Zero());
  laser_grid_normals.assign(laser_points(), Vec3(0, 0, 1));
  H.assign(pairs() * std::size_t(bins), 0.0f);
}

namespace {

void planar_grid(int nx, int ny, double ex, double ey, std::vector<Vec3>& xyz,
                 std::vector<Vec3>& normals) {
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      const double x = -ex / 2 + (ix + 0.5) * ex / nx;
      const double y = -ey / 2 + (iy + 0.5) * ey / ny;
      xyz[std::size_t(ix) * ny + iy] = Vec3(x, y, 0.0);
      normals[std::size_t(ix) * ny + iy] = Vec3(0, 0, 1);
    }
  }
}

}  // namespace

void set_planar_grid(Capture& capture, double extent_x, double extent_y) {
  planar_grid(capture.nx, capture.ny, extent_x, extent_y, capture.grid_xyz, capture.grid_normals);
  if (capture.mode == CaptureMode::Confocal) {
    capture.laser_grid_xyz = capture.grid_xyz;
    capture.laser_grid_normals = capture.grid_normals;
  }
}

void set_planar_laser_grid(Capture& capture, double extent_x, double extent_y) {
  planar_grid(capture.laser_nx, capture.laser_ny, extent_x, extent_y, capture.laser_grid_xyz,
              capture.laser_grid_normals);
}

}  // namespace ellipsis
