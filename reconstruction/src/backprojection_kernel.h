// Private to backprojection.cpp: the inner kernel of confocal backprojection, in scalar, AVX2
// and AVX-512 versions chosen at run time (the library is built for baseline x86-64).
#pragma once

#include <string>

namespace ellipsis::detail {

struct BackprojectionKernel {
  int nz = 0;                // accumulator stride: the voxel depth count rounded up to 16
  int padded_bins = 0;       // bins + 3
  const float* z = nullptr;  // nz voxel depths (the padding repeats the last depth)
  // Per scan point, 2 * padded_bins floats: pairs {P[i], P[i + 1]} of the padded density
  // P[0] = 0, P[k + 1] = H[k] / dt (k < bins), P[bins + 1] = P[bins + 2] = 0.
  const float* pairs = nullptr;
  const float* sx = nullptr;  // scan point coordinates
  const float* sy = nullptr;
  const float* sz = nullptr;
  const float* offset = nullptr;  // per point: device legs (if in the times) - t_start, metres
  float inv_dt = 0.0f;
  int falloff = 0;  // weight r^falloff: 0, 2 or 4
};

// For the voxel columns (cx[c], cy[c]), c < columns, and scan points [s0, s1):
//   acc[c * nz + iz] += w(r) * lerp(P_s, u),  r = |(cx, cy, z[iz]) - s|,
//   u = (2 r + offset_s) / dt + 0.5 clamped to [0, bins + 1]   (padded bin-centre coordinate).
void backproject_tile(const BackprojectionKernel& k, int columns, const float* cx, const float* cy,
                      int s0, int s1, float* acc);

// The instruction set the kernel runs with on this machine: "avx512", "avx2" or "scalar".
const char* backprojection_isa();

// Forces "scalar", "avx2" or "avx512" (for tests and benchmarks of each path); false, and no
// change, when this CPU lacks it. Not thread-safe: call before backprojecting.
bool set_backprojection_isa(const std::string& isa);

}  // namespace ellipsis::detail
