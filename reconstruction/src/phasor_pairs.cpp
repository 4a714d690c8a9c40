// Phasor fields in their original non-confocal formulation (Liu et al., Nature 572, 2019): the
// laser spot l is a virtual point source emitting the phasor wave P(t) at time 0, the sensor
// grid is the virtual aperture. A scatterer at v returns at path |v - l| + |v - s|, so at
// frequency f the wall field A_f(s) = P-hat(f) H-hat_ls(f) carries the phase
// exp(-i 2 pi f (|v - l| + |v - s|)). Focusing at v:
//   - the sensor leg |v - s| is undone by Rayleigh-Sommerfeld propagation of A_f from the
//     sensor grid, one way (wavenumber 2 pi f per metre, not the confocal round trip's 4 pi f),
//     per depth plane by the angular-spectrum transfer function exp(i z sqrt(K^2 - |2 pi u|^2)),
//     band-limited as in Matsushima & Shimobaba (Opt. Express 17, 2009);
//   - the illumination leg |v - l| is known exactly for a single spot: each voxel's field is
//     multiplied by exp(+i 2 pi f |v - l|) (the virtual illumination's wavefront);
//   - frequencies are summed (the phasor field at time 0) and, for exhaustive captures, the
//     single-spot fields of every laser spot coherently (their foci agree at a scatterer).
// Then the magnitude, normalised to 1. The illumination phase varies per voxel, so each
// (laser spot, frequency) pair needs its own inverse 2-D FFT per depth plane: cost
// laser spots x frequencies x planes x N^2 log N.
#include "phasor_pairs.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "ellipsis/core/error.h"
#include "ellipsis/recon/fft.h"
#include "ellipsis/recon/confocal_layout.h"

namespace ellipsis::detail {

namespace {

// Depth planes propagated at once: bounds the temporary fields to kPlaneBlock padded planes.
constexpr int kPlaneBlock = 32;

}  // namespace

Volume phasor_reconstruct_pairs(const Capture& prepared, const PhasorOptions& opts) {
  // Frequencies f_q = q / (K dt) (cycles per metre of path) inside P's band.
  const PhasorBand pb = phasor_band(opts, sensor_grid_layout(prepared, "pf"), [&](int m) {
    return sensor_grid_layout(prepared, "pf", m);
  });
  const ConfocalLayout& L = pb.layout;
  const int nx = L.nx, ny = L.ny, K = L.m, px = 2 * nx, py = 2 * ny;
  const int nz = L.j1 - L.j0;
  const double pi = std::numbers::pi;
  const int nq = int(pb.q.size());

  Volume V = make_layout_volume(L);  // depths z = (j + 0.5) dt / 2, as for confocal captures
  const std::size_t plane = std::size_t(px) * py, S = std::size_t(nx) * ny;
  std::vector<std::complex<float>> U(std::size_t(nz) * S);  // focused field, (iz, ix, iy)
  const int kc = K / 2 + 1;
  fft::Buffer<float> hist(S * K);
  fft::Buffer<fft::cfloat> spec(S * kc);
  fft::Buffer<fft::cfloat> field(std::size_t(nq) * plane);
  fft::Buffer<fft::cfloat> prop(std::size_t(kPlaneBlock) * plane);
  const std::vector<float> weight = depth_weights(K, opts.falloff);
  const double Dx = nx * L.dx, Dy = ny * L.dy;

  const std::size_t lasers = prepared.mode == CaptureMode::Exhaustive ? prepared.laser_points() : 1;
  for (std::size_t l = 0; l < lasers; ++l) {
    const Vec3 spot = prepared.laser_grid_xyz[l];
    // Time spectra of the histograms of the pairs (l, s), s over the sensor grid.
    tbb::parallel_for(0, nx, [&](int ix) {
      for (int iy = 0; iy < ny; ++iy) {
        const std::size_t s = prepared.point_index(L.source_ix[ix], L.source_iy[iy]);
        const std::size_t pair = prepared.mode == CaptureMode::Exhaustive ? l * S + s : s;
        float* h = hist.data() + (std::size_t(ix) * ny + iy) * K;
        align_histogram(prepared, L, prepared.pair_histogram(pair), h);
        for (int j = 0; j < K; ++j) h[j] *= weight[j];
      }
    });
    fft::r2c({{K, 1, 1}}, {{int(S), K, kc}}, hist.data(), spec.data());
    // Wall fields A_q (phasor.cpp), zero-padded, and their 2-D FFTs.
    phasor_wall_fields(pb, spec.data(), field.data());

    for (int b = 0; b < nq; ++b) {
      const double f = pb.q[b] * pb.df, lam = 1.0 / f, Kq = 2.0 * pi * f;
      const fft::cfloat* A = field.data() + b * plane;
      for (int z0 = 0; z0 < nz; z0 += kPlaneBlock) {
        const int planes = std::min(kPlaneBlock, nz - z0);
        // Angular-spectrum propagation of A to each plane of the block (band-limited: a
        // spatial frequency u is the local frequency f d / R of exp(i K R) at lateral offset d;
        // offsets up to D = n spacing fit the padded window: keep u while
        // z^2 < D^2 (1 / (lambda u)^2 - 1)).
        tbb::parallel_for(0, planes, [&](int p) {
          const double z = V.z[z0 + p];
          fft::cfloat* out = prop.data() + p * plane;
          for (int kx = 0; kx < px; ++kx) {
            const double ux = (kx <= nx ? kx : kx - px) / (px * L.dx);
            for (int ky = 0; ky < py; ++ky) {
              const double uy = (ky <= ny ? ky : ky - py) / (py * L.dy);
              const double k2 = Kq * Kq - 4.0 * pi * pi * (ux * ux + uy * uy);
              bool keep = k2 > 0.0;
              if (keep && ux != 0.0) keep = z * z < Dx * Dx * (1.0 / (lam * lam * ux * ux) - 1.0);
              if (keep && uy != 0.0) keep = z * z < Dy * Dy * (1.0 / (lam * lam * uy * uy) - 1.0);
              const std::size_t i = std::size_t(kx) * py + ky;
              out[i] = keep ? A[i] * std::complex<float>(std::polar(1.0, z * std::sqrt(k2)))
                            : fft::cfloat{};
            }
          }
        });
        // Inverse 2-D FFT, pruned to the data rectangle (x first, then y for ix < nx).
        fft::dft({{px, py, py}},
                 {{planes, std::ptrdiff_t(plane), std::ptrdiff_t(plane)}, {py, 1, 1}},
                 fft::Direction::Backward, prop.data(), prop.data());
        fft::dft({{py, 1, 1}},
                 {{planes, std::ptrdiff_t(plane), std::ptrdiff_t(plane)}, {nx, py, py}},
                 fft::Direction::Backward, prop.data(), prop.data());
        // The illumination leg: exp(+i 2 pi f |v - l|) per voxel, summed into U.
        tbb::parallel_for(0, planes, [&](int p) {
          const int iz = z0 + p;
          const fft::cfloat* in = prop.data() + p * plane;
          std::complex<float>* u = U.data() + std::size_t(iz) * S;
          for (int ix = 0; ix < nx; ++ix)
            for (int iy = 0; iy < ny; ++iy) {
              const double rl = (Vec3(V.x[ix], V.y[iy], V.z[iz]) - spot).norm();
              u[std::size_t(ix) * ny + iy] +=
                  in[std::size_t(ix) * py + iy] *
                  std::complex<float>(std::polar(1.0, 2.0 * pi * f * rl));
            }
        });
      }
    }
  }

  tbb::parallel_for(0, nx, [&](int ix) {
    for (int iy = 0; iy < ny; ++iy) {
      float* out = V.data.data() + V.index(ix, iy, 0);
      for (int iz = 0; iz < nz; ++iz)
        out[iz] = std::abs(U[std::size_t(iz) * S + std::size_t(ix) * ny + iy]);
    }
  });
  normalize_volume(V);
  return V;
}

}  // namespace ellipsis::detail
