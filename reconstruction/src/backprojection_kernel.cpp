// The backprojection inner loop (see backprojection_kernel.h). Each (voxel column, scan point)
// pair walks the column's depths: r = sqrt(lateral^2 + dz^2), a continuous bin coordinate, and a
// linear interpolation between two bins of the zero-padded histogram. The two bin reads are
// gathers; GCC's generic tuning does not emit gathers, hence the explicit intrinsics.
#include "backprojection_kernel.h"

// GCC 12's AVX-512 intrinsic headers trip -Wmaybe-uninitialized on their own internals.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace ellipsis::detail {

namespace {

template <int kFalloff>
float weight(float r2) {
  return kFalloff == 4 ? r2 * r2 : kFalloff == 2 ? r2 : 1.0f;
}

template <int kFalloff>
void tile_scalar(const BackprojectionKernel& k, int columns, const float* cx, const float* cy,
                 int s0, int s1, float* acc) {
  const float u_max = float(k.padded_bins - 2);  // j <= bins + 1 (a zero), j + 1 <= bins + 2
  for (int s = s0; s < s1; ++s) {
    const float* Q = k.pairs + 2 * std::size_t(s) * k.padded_bins;
    const float a = 2.0f * k.inv_dt, b = k.offset[s] * k.inv_dt + 0.5f;
    for (int c = 0; c < columns; ++c) {
      const float dx = cx[c] - k.sx[s], dy = cy[c] - k.sy[s];
      const float lateral = dx * dx + dy * dy;
      float* out = acc + std::size_t(c) * k.nz;
      for (int iz = 0; iz < k.nz; ++iz) {
        const float dz = k.z[iz] - k.sz[s];
        const float r2 = lateral + dz * dz;
        const float u = std::min(std::max(std::sqrt(r2) * a + b, 0.0f), u_max);
        const int j = int(u);
        const float f = u - float(j);
        const float p0 = Q[2 * j], p1 = Q[2 * j + 1];
        out[iz] += weight<kFalloff>(r2) * (p0 + f * (p1 - p0));
      }
    }
  }
}

template <int kFalloff>
__attribute__((target("avx2,fma"))) void tile_avx2(const BackprojectionKernel& k, int columns,
                                                   const float* cx, const float* cy, int s0, int s1,
                                                   float* acc) {
  const __m256 u_max = _mm256_set1_ps(float(k.padded_bins - 2));
  const __m256 zero = _mm256_setzero_ps();
  std::vector<float> dz2(k.nz);
  for (int s = s0; s < s1; ++s) {
    const long long* Q =
        reinterpret_cast<const long long*>(k.pairs + 2 * std::size_t(s) * k.padded_bins);
    for (int iz = 0; iz < k.nz; ++iz) dz2[iz] = (k.z[iz] - k.sz[s]) * (k.z[iz] - k.sz[s]);
    const __m256 a = _mm256_set1_ps(2.0f * k.inv_dt);
    const __m256 b = _mm256_set1_ps(k.offset[s] * k.inv_dt + 0.5f);
    for (int c = 0; c < columns; ++c) {
      const float dx = cx[c] - k.sx[s], dy = cy[c] - k.sy[s];
      const __m256 lateral = _mm256_set1_ps(dx * dx + dy * dy);
      float* out = acc + std::size_t(c) * k.nz;
      for (int iz = 0; iz < k.nz; iz += 8) {
        const __m256 r2 = _mm256_add_ps(lateral, _mm256_loadu_ps(dz2.data() + iz));
        __m256 u = _mm256_fmadd_ps(_mm256_sqrt_ps(r2), a, b);
        u = _mm256_min_ps(_mm256_max_ps(u, zero), u_max);
        const __m256i j = _mm256_cvttps_epi32(u);
        const __m256 f = _mm256_sub_ps(u, _mm256_cvtepi32_ps(j));
        // Pairs {P[j], P[j + 1]} of lanes 0-3 and 4-7, then split into evens and odds.
        const __m256 g0 =
            _mm256_castsi256_ps(_mm256_i32gather_epi64(Q, _mm256_castsi256_si128(j), 8));
        const __m256 g1 =
            _mm256_castsi256_ps(_mm256_i32gather_epi64(Q, _mm256_extracti128_si256(j, 1), 8));
        // shuffle_ps works per 128-bit lane: [g0 lo evens, g1 lo evens | g0 hi evens, g1 hi
        // evens] = lanes (0 1 4 5 | 2 3 6 7); permute4x64 restores 0..7.
        const __m256 e = _mm256_shuffle_ps(g0, g1, _MM_SHUFFLE(2, 0, 2, 0));
        const __m256 o = _mm256_shuffle_ps(g0, g1, _MM_SHUFFLE(3, 1, 3, 1));
        const __m256 p0 =
            _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(e), _MM_SHUFFLE(3, 1, 2, 0)));
        const __m256 p1 =
            _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(o), _MM_SHUFFLE(3, 1, 2, 0)));
        const __m256 v = _mm256_fmadd_ps(f, _mm256_sub_ps(p1, p0), p0);
        __m256 w = _mm256_set1_ps(1.0f);
        if constexpr (kFalloff == 2) w = r2;
        if constexpr (kFalloff == 4) w = _mm256_mul_ps(r2, r2);
        _mm256_storeu_ps(out + iz, _mm256_fmadd_ps(w, v, _mm256_loadu_ps(out + iz)));
      }
    }
  }
}

// AVX-512: one 64-bit gather fetches both interpolation neighbours {P[j], P[j + 1]} of a voxel
// from the pair table, halving the gathered elements (what gathers cost on AMD, whose gathers
// are microcoded: 1.8x faster than two 32-bit gathers); two permutes split the pairs again.
template <int kFalloff>
__attribute__((target("avx512f"))) void tile_avx512(const BackprojectionKernel& k, int columns,
                                                    const float* cx, const float* cy, int s0,
                                                    int s1, float* acc) {
  const __m512 u_max = _mm512_set1_ps(float(k.padded_bins - 2));
  const __m512 zero = _mm512_setzero_ps();
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  std::vector<float> dz2(k.nz);
  for (int s = s0; s < s1; ++s) {
    const long long* Q =
        reinterpret_cast<const long long*>(k.pairs + 2 * std::size_t(s) * k.padded_bins);
    for (int iz = 0; iz < k.nz; ++iz) dz2[iz] = (k.z[iz] - k.sz[s]) * (k.z[iz] - k.sz[s]);
    const __m512 a = _mm512_set1_ps(2.0f * k.inv_dt);
    const __m512 b = _mm512_set1_ps(k.offset[s] * k.inv_dt + 0.5f);
    for (int c = 0; c < columns; ++c) {
      const float dx = cx[c] - k.sx[s], dy = cy[c] - k.sy[s];
      const __m512 lateral = _mm512_set1_ps(dx * dx + dy * dy);
      float* out = acc + std::size_t(c) * k.nz;
      for (int iz = 0; iz < k.nz; iz += 16) {
        const __m512 r2 = _mm512_add_ps(lateral, _mm512_loadu_ps(dz2.data() + iz));
        __m512 u = _mm512_fmadd_ps(_mm512_sqrt_ps(r2), a, b);
        u = _mm512_min_ps(_mm512_max_ps(u, zero), u_max);
        const __m512i j = _mm512_cvttps_epi32(u);
        const __m512 f = _mm512_sub_ps(u, _mm512_cvtepi32_ps(j));
        const __m512 g0 =
            _mm512_castsi512_ps(_mm512_i32gather_epi64(_mm512_castsi512_si256(j), Q, 8));
        const __m512 g1 =
            _mm512_castsi512_ps(_mm512_i32gather_epi64(_mm512_extracti64x4_epi64(j, 1), Q, 8));
        const __m512 p0 = _mm512_permutex2var_ps(g0, even, g1);
        const __m512 p1 = _mm512_permutex2var_ps(g0, odd, g1);
        const __m512 v = _mm512_fmadd_ps(f, _mm512_sub_ps(p1, p0), p0);
        __m512 w = _mm512_set1_ps(1.0f);
        if constexpr (kFalloff == 2) w = r2;
        if constexpr (kFalloff == 4) w = _mm512_mul_ps(r2, r2);
        _mm512_storeu_ps(out + iz, _mm512_fmadd_ps(w, v, _mm512_loadu_ps(out + iz)));
      }
    }
  }
}

enum class Isa { Scalar, Avx2, Avx512 };

Isa detect_isa() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return Isa::Avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Isa::Avx2;
  return Isa::Scalar;
}

Isa g_isa = detect_isa();

template <int kFalloff>
void dispatch(const BackprojectionKernel& k, int columns, const float* cx, const float* cy, int s0,
              int s1, float* acc) {
  // nz is a multiple of 16, so both vector widths run without remainder loops.
  switch (g_isa) {
    case Isa::Avx512:
      return tile_avx512<kFalloff>(k, columns, cx, cy, s0, s1, acc);
    case Isa::Avx2:
      return tile_avx2<kFalloff>(k, columns, cx, cy, s0, s1, acc);
    case Isa::Scalar:
      return tile_scalar<kFalloff>(k, columns, cx, cy, s0, s1, acc);
  }
}

}  // namespace

void backproject_tile(const BackprojectionKernel& k, int columns, const float* cx, const float* cy,
                      int s0, int s1, float* acc) {
  if (k.falloff == 4) return dispatch<4>(k, columns, cx, cy, s0, s1, acc);
  if (k.falloff == 2) return dispatch<2>(k, columns, cx, cy, s0, s1, acc);
  dispatch<0>(k, columns, cx, cy, s0, s1, acc);
}

const char* backprojection_isa() {
  return g_isa == Isa::Avx512 ? "avx512" : g_isa == Isa::Avx2 ? "avx2" : "scalar";
}

bool set_backprojection_isa(const std::string& isa) {
  __builtin_cpu_init();
  if (isa == "scalar") {
    g_isa = Isa::Scalar;
  } else if (isa == "avx2" && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    g_isa = Isa::Avx2;
  } else if (isa == "avx512" && __builtin_cpu_supports("avx512f")) {
    g_isa = Isa::Avx512;
  } else {
    return false;
  }
  return true;
}

}  // namespace ellipsis::detail
