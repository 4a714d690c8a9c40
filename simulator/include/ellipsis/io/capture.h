// The one in-memory capture type, whatever file it came from (our tal-layout HDF5, the Zaragoza
// dataset layout, Stanford .mat): a transient per (laser spot, sensor spot) pair on the relay
// wall, in one of three capture modes (docs/conventions.md "Non-confocal captures"):
// - confocal:   laser spot = sensor spot; one pair per sensor spot.
// - single:     one laser spot (laser grid 1 x 1), every sensor spot.
// - exhaustive: every laser spot x every sensor spot.
//
// Units (docs/conventions.md): lengths in metres, time as optical path length in metres. Bin k
// holds the integral of the signal over [t_start + k*delta_t, t_start + (k+1)*delta_t).
//
// Memory layout: pair p's histogram is H[p * bins .. (p + 1) * bins) (time fastest), which is
// what renderers write and backprojection reads. Sensor spot (ix, iy) has index ix * ny + iy;
// laser spot (lx, ly) has index lx * laser_ny + ly. Pair index: confocal and single, the sensor
// index; exhaustive, laser_index * (nx * ny) + sensor_index. The tal file layouts (T, Sx, Sy) and
// (T, Lx, Ly, Sx, Sy) are produced by the writer.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace ellipsis {

using Vec3 = Eigen::Vector3d;

enum class CaptureMode { Confocal, Single, Exhaustive };

const char* to_string(CaptureMode mode);  // "confocal", "single", "exhaustive"

struct Capture {
  CaptureMode mode = CaptureMode::Confocal;
  int nx = 0;            // sensor spots along x (tal Sx)
  int ny = 0;            // sensor spots along y (tal Sy)
  int laser_nx = 0;      // laser spots along x (tal Lx): confocal = nx, single = 1
  int laser_ny = 0;      // laser spots along y (tal Ly): confocal = ny, single = 1
  int bins = 0;          // time bins (tal T)
  double delta_t = 0.0;  // bin width, metres of optical path
  double t_start = 0.0;  // start of bin 0, metres
  // True when times include |laser_xyz - l| + |s - sensor_xyz| (tal's
  // t_accounts_first_and_last_bounces; Zaragoza data always do).
  bool t_accounts_first_and_last_bounces = false;

  Vec3 laser_xyz = Vec3::Zero();  // device positions (not their spots)
  Vec3 sensor_xyz = Vec3::Zero();
  std::vector<Vec3> grid_xyz;      // sensor spots, index ix * ny + iy
  std::vector<Vec3> grid_normals;  // wall normals there
  // Laser spots, index lx * laser_ny + ly: confocal, a copy of the sensor grid; single, one.
  std::vector<Vec3> laser_grid_xyz;
  std::vector<Vec3> laser_grid_normals;
  std::vector<float> H;  // pairs() * bins, layout above

  std::string scene_info;     // YAML: resolved config, version, seed, timings (may be empty)
  std::string source_format;  // "ellipsis", "zaragoza", "stanford": set by the readers

  bool confocal() const { return mode == CaptureMode::Confocal; }
  std::size_t sensor_points() const { return std::size_t(nx) * ny; }
  std::size_t laser_points() const { return std::size_t(laser_nx) * laser_ny; }
  // Number of (laser, sensor) pairs, i.e. of histograms in H.
  std::size_t pairs() const {
    return mode == CaptureMode::Exhaustive ? laser_points() * sensor_points() : sensor_points();
  }
  // Laser and sensor spot indices of pair p.
  std::size_t laser_of_pair(std::size_t p) const {
    switch (mode) {
      case CaptureMode::Confocal:
        return p;
      case CaptureMode::Single:
        return 0;
      case CaptureMode::Exhaustive:
        return p / sensor_points();
    }
    return 0;
  }
  std::size_t sensor_of_pair(std::size_t p) const {
    return mode == CaptureMode::Exhaustive ? p % sensor_points() : p;
  }
  // Path length of pair p's device legs, |laser_xyz - l| + |s - sensor_xyz| (confocal: l = s):
  // what times that include the first and last bounces add to the wall-to-wall path.
  double device_legs(std::size_t p) const;
  float* pair_histogram(std::size_t p) { return H.data() + p * bins; }
  const float* pair_histogram(std::size_t p) const { return H.data() + p * bins; }

  // Confocal and single captures: sensor spot (ix, iy)'s histogram.
  std::size_t point_index(int ix, int iy) const { return std::size_t(ix) * ny + iy; }
  float* histogram(int ix, int iy) { return H.data() + point_index(ix, iy) * bins; }
  const float* histogram(int ix, int iy) const { return H.data() + point_index(ix, iy) * bins; }
  float& at(int ix, int iy, int t) { return histogram(ix, iy)[t]; }
  float at(int ix, int iy, int t) const { return histogram(ix, iy)[t]; }

  // Confocal: allocates H (zeros), grid_xyz, grid_normals and the laser grid (equal to the
  // sensor grid: fill it with set_planar_grid or copy it after setting grid_xyz).
  void resize(int nx_, int ny_, int bins_);
  // Any mode: sensor grid nx x ny, laser grid laser_nx x laser_ny (confocal: must equal the
  // sensor grid; single: 1 x 1), H of pairs() * bins zeros.
  void resize(CaptureMode mode_, int laser_nx_, int laser_ny_, int nx_, int ny_, int bins_);
};

// The device legs of a laser spot l and a sensor spot s: |laser_device - l| + |s - sensor_device|.
inline double device_legs(const Vec3& laser_device, const Vec3& laser_spot, const Vec3& sensor_spot,
                          const Vec3& sensor_device) {
  return (laser_device - laser_spot).norm() + (sensor_spot - sensor_device).norm();
}

// The contract's scan grid on the default wall (z = 0, normal +z), cell centres:
// x_i = -Ex/2 + (i + 0.5) Ex/Nx, y_j = -Ey/2 + (j + 0.5) Ey/Ny. Sets the sensor grid and, for a
// confocal capture, the laser grid (the same spots).
void set_planar_grid(Capture& capture, double extent_x, double extent_y);
// The laser grid of an exhaustive capture, the same rule over its own extent.
void set_planar_laser_grid(Capture& capture, double extent_x, double extent_y);

class MemoryEstimate;
// Adds the arrays Capture::resize(mode, laser_nx, laser_ny, nx, ny, bins) allocates (the grids'
// positions and normals, H) to `need`: a reader sizes a capture from a header before it resizes
// one (core/memory_budget.h). Sizes saturate: any header is safe to pass.
void add_capture_arrays(MemoryEstimate& need, CaptureMode mode, long long laser_nx,
                        long long laser_ny, long long nx, long long ny, long long bins);

}  // namespace ellipsis
