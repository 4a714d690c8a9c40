// Ground truth of a hidden scene: depth and normal maps seen orthographically from the wall
// along +z, on a grid of cell centres over [-Ex/2, Ex/2] x [-Ey/2, Ey/2] at z = 0 (the same
// convention as the scan grid). depth = z of the first hit, -1 where nothing is hit; normal =
// unit normal at the hit, oriented towards the wall (n_z <= 0), (0,0,0) where nothing is hit.
// Stored in a sidecar HDF5 file next to the capture (`render.h5` -> `render.gt.h5`), never in
// the capture itself.
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace ellipsis {

struct GroundTruth {
  int nx = 0, ny = 0;
  double extent_x = 0.0, extent_y = 0.0;
  std::vector<float> depth;   // nx * ny, index ix * ny + iy
  std::vector<float> normal;  // nx * ny * 3, index (ix * ny + iy) * 3 + c

  double x(int ix) const { return -extent_x / 2 + (ix + 0.5) * extent_x / nx; }
  double y(int iy) const { return -extent_y / 2 + (iy + 0.5) * extent_y / ny; }
};

// Sidecar path of a capture path: "a/b/render.h5" -> "a/b/render.gt.h5".
std::filesystem::path ground_truth_path(const std::filesystem::path& capture_path);

// HDF5 keys: depth (X, Y) float32, normal (X, Y, 3) float32, x (X), y (Y) float32.
void write_ground_truth(const GroundTruth& gt, const std::filesystem::path& path);  // atomic
GroundTruth read_ground_truth(const std::filesystem::path& path);  // InputError if malformed

}  // namespace ellipsis
