// Private to the backprojections (backprojection.cpp, backprojection_pairs.cpp): the volume's
// voxel columns visited in tiles. One scan point's histogram (a few KB) stays in L1 while it is
// backprojected into every column of a tile, and a tile's accumulators (kColumnTile^2 x depths
// floats) stay in L1/L2 too, so each histogram is read once per tile.
#pragma once

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <vector>

#include "ellipsis/recon/volume.h"

namespace ellipsis::detail {

inline constexpr int kColumnTile = 8;  // voxel columns per tile side

// For every tile of at most kColumnTile x kColumnTile columns, in parallel:
// `tile(columns, cx, cy, acc)` adds to `acc` (zeroed; column c's depth k at c * stride + k,
// stride >= volume.nz()) the backprojection into the tile's columns at (cx[c], cy[c]); the first
// volume.nz() depths of every column are then added to the volume.
template <class TileFn>
void backproject_column_tiles(Volume& volume, int stride, const TileFn& tile) {
  const int nz = volume.nz();
  const int tiles_x = (volume.nx() + kColumnTile - 1) / kColumnTile;
  const int tiles_y = (volume.ny() + kColumnTile - 1) / kColumnTile;
  constexpr int kMax = kColumnTile * kColumnTile;
  tbb::parallel_for(
      tbb::blocked_range2d<int>(0, tiles_x, 1, 0, tiles_y, 1),
      [&](const tbb::blocked_range2d<int>& range) {
        std::vector<float> acc(std::size_t(kMax) * stride);
        float cx[kMax], cy[kMax];
        int ix_of[kMax], iy_of[kMax];
        for (int tx = range.rows().begin(); tx != range.rows().end(); ++tx) {
          for (int ty = range.cols().begin(); ty != range.cols().end(); ++ty) {
            int columns = 0;
            for (int ix = tx * kColumnTile; ix < std::min(volume.nx(), (tx + 1) * kColumnTile); ++ix)
              for (int iy = ty * kColumnTile; iy < std::min(volume.ny(), (ty + 1) * kColumnTile);
                   ++iy) {
                cx[columns] = float(volume.x[ix]);
                cy[columns] = float(volume.y[iy]);
                ix_of[columns] = ix;
                iy_of[columns] = iy;
                ++columns;
              }
            std::fill(acc.begin(), acc.end(), 0.0f);
            tile(columns, cx, cy, acc.data());
            for (int c = 0; c < columns; ++c) {
              float* out = volume.data.data() + volume.index(ix_of[c], iy_of[c], 0);
              for (int iz = 0; iz < nz; ++iz) out[iz] += acc[std::size_t(c) * stride + iz];
            }
          }
        }
      });
}

}  // namespace ellipsis::detail
