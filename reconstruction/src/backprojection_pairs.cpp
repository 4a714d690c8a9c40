// General ellipsoidal backprojection (Velten et al. 2012 for any illumination and sensing
// spots): the three-bounce path l -> v -> s has length |v - l| + |v - s|, so voxel v collects
// each pair's signal density at that length. Pairs are processed in blocks, so the padded
// densities take O(block) memory whatever the capture size; within a block, voxel columns are
// processed in tiles in parallel (each tile owned by one task, pairs summed in a fixed order:
// the result does not depend on the thread count).
#include "backprojection_pairs.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "column_tiles.h"

namespace ellipsis::detail {

namespace {

constexpr std::size_t kPairBlock = 256;  // pairs whose densities are held at once

struct PairGeometry {
  float lx, ly, lz, sx, sy, sz;
  float offset;  // device legs (when in the times) - t_start, metres
};

template <int kFalloff>
void tile_pairs(const float* P, int padded, const PairGeometry* geo, std::size_t pairs,
                const float* z, int nz, float inv_dt, int columns, const float* cx, const float* cy,
                float* acc) {
  const float u_max = float(padded - 2);
  for (std::size_t q = 0; q < pairs; ++q) {
    const PairGeometry& g = geo[q];
    const float* h = P + q * std::size_t(padded);
    const float b = g.offset * inv_dt + 0.5f;
    for (int c = 0; c < columns; ++c) {
      const float dlx = cx[c] - g.lx, dly = cy[c] - g.ly;
      const float dsx = cx[c] - g.sx, dsy = cy[c] - g.sy;
      const float lat_l = dlx * dlx + dly * dly, lat_s = dsx * dsx + dsy * dsy;
      float* out = acc + std::size_t(c) * nz;
      for (int iz = 0; iz < nz; ++iz) {
        const float dzl = z[iz] - g.lz, dzs = z[iz] - g.sz;
        const float rl2 = lat_l + dzl * dzl, rs2 = lat_s + dzs * dzs;
        const float rl = std::sqrt(rl2), rs = std::sqrt(rs2);
        const float u = std::min(std::max((rl + rs) * inv_dt + b, 0.0f), u_max);
        const int j = int(u);
        const float f = u - float(j);
        const float v = h[j] + f * (h[j + 1] - h[j]);
        const float w = kFalloff == 4 ? rl2 * rs2 : kFalloff == 2 ? rl * rs : 1.0f;
        out[iz] += w * v;
      }
    }
  }
}

}  // namespace

void backproject_pairs(const Capture& capture, const BackprojectionOptions& opts, int window,
                       Volume& volume) {
  const int bins = capture.bins, nz = volume.nz();
  const int padded = bins + 3;  // zero before bin 0, two zeros after the last bin
  const float inv_dt = float(1.0 / capture.delta_t);
  const int falloff = opts.falloff == Falloff::R4 ? 4 : opts.falloff == Falloff::R2 ? 2 : 0;
  const std::vector<float> z(volume.z.begin(), volume.z.end());

  std::vector<float> P(kPairBlock * padded);
  std::vector<PairGeometry> geo(kPairBlock);
  std::vector<double> prefix(bins + 1, 0.0);
  for (std::size_t p0 = 0; p0 < capture.pairs(); p0 += kPairBlock) {
    const std::size_t n = std::min(kPairBlock, capture.pairs() - p0);
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t p = p0 + q;
      const float* h = capture.pair_histogram(p);
      float* d = P.data() + q * padded;
      d[0] = d[bins + 1] = d[bins + 2] = 0.0f;
      // Centred box average over `window` bins (odd: no shift in time), as a density.
      for (int t = 0; t < bins; ++t) prefix[t + 1] = prefix[t] + h[t];
      const int half = window / 2;
      for (int t = 0; t < bins; ++t) {
        const int lo = std::max(0, t - half), hi = std::min(bins, t + half + 1);
        d[t + 1] = float((prefix[hi] - prefix[lo]) / window) * inv_dt;
      }
      const Vec3& s = capture.grid_xyz[capture.sensor_of_pair(p)];
      const Vec3& l = capture.confocal() ? s : capture.laser_grid_xyz[capture.laser_of_pair(p)];
      const double legs = capture.t_accounts_first_and_last_bounces ? capture.device_legs(p) : 0.0;
      geo[q] = {float(l.x()),
                float(l.y()),
                float(l.z()),
                float(s.x()),
                float(s.y()),
                float(s.z()),
                float(legs - capture.t_start)};
    }
    auto run = falloff == 4   ? tile_pairs<4>
               : falloff == 2 ? tile_pairs<2>
                              : tile_pairs<0>;
    backproject_column_tiles(
        volume, nz, [&](int columns, const float* cx, const float* cy, float* acc) {
          run(P.data(), padded, geo.data(), n, z.data(), nz, inv_dt, columns, cx, cy, acc);
        });
  }
}

}  // namespace ellipsis::detail
