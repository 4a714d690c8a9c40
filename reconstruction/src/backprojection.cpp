#include "ellipsis/recon/backprojection.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "backprojection_kernel.h"
#include "backprojection_pairs.h"
#include "column_tiles.h"
#include "ellipsis/core/error.h"

namespace ellipsis {

void parse_volume_grid_options(const ConfigNode& node, VolumeGridOptions& opts) {
  const std::array<long long, 3> res = node.get_ints<3>(
      "resolution", {opts.resolution[0], opts.resolution[1], opts.resolution[2]}, 1, 4096);
  for (int i = 0; i < 3; ++i) opts.resolution[i] = int(res[i]);
  opts.x = node.get_doubles<2>("x", opts.x);
  opts.y = node.get_doubles<2>("y", opts.y);
  opts.z = node.get_doubles<2>("z", opts.z);
  for (const char* key : {"x", "y", "z"}) {
    const std::array<double, 2> r = node.get_doubles<2>(key, {0.0, 0.0});
    if (r[1] < r[0]) node.child(key).fail("range [lo, hi] needs lo <= hi");
  }
  node.reject_unread_keys();
}

namespace {

// The extent of the scan grid along one axis: the span of the cell centres widened by half a
// cell each side (the contract's grid: centres at -E/2 + (i + 0.5) E/N).
std::array<double, 2> scan_range(const Capture& c, int axis) {
  double lo = 1e300, hi = -1e300;
  for (const Vec3& p : c.grid_xyz) {
    lo = std::min(lo, p[axis]);
    hi = std::max(hi, p[axis]);
  }
  const int n = axis == 0 ? c.nx : c.ny;
  const double half_cell = n > 1 ? 0.5 * (hi - lo) / (n - 1) : 0.0;
  return {lo - half_cell, hi + half_cell};
}

}  // namespace

Volume make_volume_grid(const Capture& capture, const VolumeGridOptions& opts) {
  if (capture.grid_xyz.empty()) throw InputError("capture has no scan points");
  std::array<double, 2> x = opts.x, y = opts.y, z = opts.z;
  if (x[0] == x[1]) x = scan_range(capture, 0);
  if (y[0] == y[1]) y = scan_range(capture, 1);
  if (z[0] == z[1]) {
    z = {std::max(0.0, capture.t_start / 2),
         (capture.t_start + capture.bins * capture.delta_t) / 2};
    if (z[1] <= z[0]) throw InputError("the capture's bins cover no positive depth");
  }
  Volume v;
  v.x = Volume::cell_centres(x[0], x[1], opts.resolution[0]);
  v.y = Volume::cell_centres(y[0], y[1], opts.resolution[1]);
  v.z = Volume::cell_centres(z[0], z[1], opts.resolution[2]);
  v.allocate();
  return v;
}

void parse_backprojection_options(const ConfigNode& node, BackprojectionOptions& opts) {
  opts.antialias = node.get_bool("antialias", opts.antialias);
  const std::string fallback = opts.falloff == Falloff::None ? "none"
                               : opts.falloff == Falloff::R2 ? "r2"
                                                             : "r4";
  const std::string f = node.get_choice("falloff", fallback, {"none", "r2", "r4"});
  opts.falloff = f == "none" ? Falloff::None : f == "r2" ? Falloff::R2 : Falloff::R4;
  node.reject_unread_keys();
}

int antialias_window(const Capture& capture, const BackprojectionOptions& opts,
                     const Volume& volume) {
  if (!opts.antialias || volume.nz() < 2 || !(capture.delta_t > 0.0)) return 1;
  const double dz = (volume.z.back() - volume.z.front()) / (volume.nz() - 1);
  // The largest odd number of bins within the path-length step 2 dz between voxel depths.
  const int ratio = int(std::floor(2.0 * dz / capture.delta_t + 1e-9));
  const int odd = ratio % 2 == 1 ? ratio : ratio - 1;
  return std::max(1, odd);
}

void backproject(const Capture& capture, const BackprojectionOptions& opts, Volume& volume) {
  const int points = capture.nx * capture.ny;
  if (points == 0 || capture.bins == 0) return;
  if (!(capture.delta_t > 0.0)) throw InputError("capture bin width must be positive");
  if (volume.data.size() != std::size_t(volume.nx()) * volume.ny() * volume.nz()) volume.allocate();
  const int nz = volume.nz();
  if (nz == 0 || volume.nx() == 0 || volume.ny() == 0) return;
  if (!capture.confocal()) {
    // Single-laser and exhaustive captures: the general ellipsoidal form, |v - l| + |v - s|.
    detail::backproject_pairs(capture, opts, antialias_window(capture, opts, volume), volume);
    return;
  }

  // Padded densities. u in [0, bins + 1] after clamping: index 0 is the zero before bin 0 and
  // indices bins + 1, bins + 2 the zeros after the last bin, so out-of-range paths read 0.
  const int padded = capture.bins + 3;
  std::vector<float> pairs(2 * std::size_t(points) * padded, 0.0f);
  std::vector<float> P(padded + 1, 0.0f);
  std::vector<float> sx(points), sy(points), sz(points), offset(points);
  const float inv_dt = float(1.0 / capture.delta_t);
  const int window = antialias_window(capture, opts, volume);
  std::vector<double> prefix(capture.bins + 1);
  for (int p = 0; p < points; ++p) {
    const float* h = capture.H.data() + std::size_t(p) * capture.bins;
    if (window <= 1) {
      for (int t = 0; t < capture.bins; ++t) P[t + 1] = h[t] * inv_dt;
    } else {
      // Centred box average over `window` bins (odd, so no shift in time), zeros beyond.
      for (int t = 0; t < capture.bins; ++t) prefix[t + 1] = prefix[t] + h[t];
      const int half = window / 2;
      for (int t = 0; t < capture.bins; ++t) {
        const int lo = std::max(0, t - half), hi = std::min(capture.bins, t + half + 1);
        P[t + 1] = float((prefix[hi] - prefix[lo]) / window) * inv_dt;
      }
    }
    float* Q = pairs.data() + 2 * std::size_t(p) * padded;
    for (int i = 0; i < padded; ++i) {
      Q[2 * i] = P[i];
      Q[2 * i + 1] = P[i + 1];
    }
    const Vec3& s = capture.grid_xyz[p];
    sx[p] = float(s.x());
    sy[p] = float(s.y());
    sz[p] = float(s.z());
    const double legs = capture.t_accounts_first_and_last_bounces ? capture.device_legs(p) : 0.0;
    offset[p] = float(legs - capture.t_start);
  }
  // Depths padded to a multiple of 16 (the SIMD width); the padding's results are dropped.
  const int nz_padded = (nz + 15) / 16 * 16;
  std::vector<float> z(nz_padded, float(volume.z.back()));
  std::copy(volume.z.begin(), volume.z.end(), z.begin());
  detail::BackprojectionKernel kernel;
  kernel.nz = nz_padded;
  kernel.padded_bins = padded;
  kernel.z = z.data();
  kernel.pairs = pairs.data();
  kernel.sx = sx.data();
  kernel.sy = sy.data();
  kernel.sz = sz.data();
  kernel.offset = offset.data();
  kernel.inv_dt = inv_dt;
  kernel.falloff = opts.falloff == Falloff::R4 ? 4 : opts.falloff == Falloff::R2 ? 2 : 0;

  detail::backproject_column_tiles(
      volume, nz_padded, [&](int columns, const float* cx, const float* cy, float* acc) {
        detail::backproject_tile(kernel, columns, cx, cy, 0, points, acc);
      });
}

}  // namespace ellipsis
