// A reconstructed volume over the hidden space in front of the wall: voxel (ix, iy, iz) has its
// centre at (x[ix], y[iy], z[iz]) metres, z = depth from the wall. The x, y axes are the capture's
// (scan point ix of the capture lies at the same x as voxel column ix when the grids coincide).
#pragma once

#include <cstddef>
#include <vector>

namespace ellipsis {

struct Volume {
  std::vector<double> x, y, z;  // voxel-centre coordinates, metres (increasing)
  std::vector<float> data;      // x.size() * y.size() * z.size(), index (ix * ny + iy) * nz + iz

  int nx() const { return int(x.size()); }
  int ny() const { return int(y.size()); }
  int nz() const { return int(z.size()); }
  std::size_t index(int ix, int iy, int iz) const {
    return (std::size_t(ix) * ny() + iy) * nz() + iz;
  }
  float& at(int ix, int iy, int iz) { return data[index(ix, iy, iz)]; }
  float at(int ix, int iy, int iz) const { return data[index(ix, iy, iz)]; }

  // Uniform axes of cell centres over [lo, hi]: c_i = lo + (i + 0.5) (hi - lo) / n.
  static std::vector<double> cell_centres(double lo, double hi, int n);
  void allocate() { data.assign(x.size() * y.size() * z.size(), 0.0f); }
};

}  // namespace ellipsis
