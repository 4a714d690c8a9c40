// The one in-memory capture type: a confocal transient over a planar scan grid on the relay wall,
// whatever file it came from (our tal-layout HDF5, the Zaragoza dataset layout, Stanford .mat).
//
// Units (CONVENTIONS.md): lengths in metres, time as optical path length in metres. Bin k holds
// the integral of the signal over [t_start + k*delta_t, t_start + (k+1)*delta_t).
//
// Memory layout: H(ix, iy, t) = H[(ix * ny + iy) * bins + t] (time fastest), so each scan point's
// histogram is contiguous, which is what renderers write and backprojection reads. The tal file
// layout (T, Sx, Sy) is produced by the writer.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace ellipsis {

using Vec3 = Eigen::Vector3d;

struct Capture {
  int nx = 0;    // scan points along x (tal Sx)
  int ny = 0;    // scan points along y (tal Sy)
  int bins = 0;  // time bins (tal T)
  double delta_t = 0.0;  // bin width, metres of optical path
  double t_start = 0.0;  // start of bin 0, metres
  // True when times include |laser_xyz - l| + |s - sensor_xyz| (tal's
  // t_accounts_first_and_last_bounces; Zaragoza data always do).
  bool t_accounts_first_and_last_bounces = false;

  Vec3 laser_xyz = Vec3::Zero();   // device positions (not their spots)
  Vec3 sensor_xyz = Vec3::Zero();
  std::vector<Vec3> grid_xyz;      // scan (= laser = sensor) spots, index ix * ny + iy
  std::vector<Vec3> grid_normals;  // wall normals there
  std::vector<float> H;            // nx * ny * bins, layout above

  std::string scene_info;     // YAML: resolved config, version, seed, timings (may be empty)
  std::string source_format;  // "ellipsis", "zaragoza", "stanford": set by the readers

  std::size_t point_index(int ix, int iy) const { return std::size_t(ix) * ny + iy; }
  float* histogram(int ix, int iy) { return H.data() + point_index(ix, iy) * bins; }
  const float* histogram(int ix, int iy) const { return H.data() + point_index(ix, iy) * bins; }
  float& at(int ix, int iy, int t) { return histogram(ix, iy)[t]; }
  float at(int ix, int iy, int t) const { return histogram(ix, iy)[t]; }

  // Allocates H (zeros), grid_xyz, grid_normals for the given sizes.
  void resize(int nx_, int ny_, int bins_);
};

// The contract's scan grid on the default wall (z = 0, normal +z), cell centres:
// x_i = -Ex/2 + (i + 0.5) Ex/Nx, y_j = -Ey/2 + (j + 0.5) Ey/Ny.
void set_planar_grid(Capture& capture, double extent_x, double extent_y);

}  // namespace ellipsis
