#include "ellipsis/recon/phasor.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "ellipsis/core/error.h"
#include "ellipsis/recon/fft.h"
#include "phasor_pairs.h"

namespace ellipsis {

PhasorOptions default_phasor_options(const std::string& /*source_format*/) {
  return PhasorOptions{};
}

void parse_phasor_options(const ConfigNode& node, PhasorOptions& opts) {
  opts.wavelength = node.get_double("wavelength", opts.wavelength, 0.0, 1e3);
  opts.cycles = node.get_double("cycles", opts.cycles, 0.1, 1e3);
  opts.band_threshold = node.get_double("band_threshold", opts.band_threshold, 1e-9, 0.999);
  const std::string f =
      node.get_choice("falloff", depth_weight_name(opts.falloff), {"none", "z2", "z4"});
  opts.falloff = parse_depth_weight(f);
  node.reject_unread_keys();
}

double phasor_wavelength(const PhasorOptions& opts, const ConfocalLayout& layout) {
  return opts.wavelength > 0.0 ? opts.wavelength : 4.0 * std::max(layout.dx, layout.dy);
}

namespace detail {

PhasorBand phasor_band(const PhasorOptions& opts, const ConfocalLayout& unpadded,
                       const std::function<ConfocalLayout(int)>& padded) {
  PhasorBand b;
  b.lambda = phasor_wavelength(opts, unpadded);
  const double sigma = opts.cycles * b.lambda / 6.0;
  b.layout = padded(unpadded.j1 + int(std::ceil(6.0 * sigma / unpadded.dt)) + 1);
  const int K = b.layout.m;
  const double pi = std::numbers::pi;
  const double f0 = 1.0 / b.lambda;
  b.df = 1.0 / (K * b.layout.dt);
  for (int q = 1; q <= K / 2; ++q) {
    const double d = q * b.df - f0;
    const double g = std::exp(-2.0 * pi * pi * sigma * sigma * d * d);  // P-hat / its peak
    if (g >= opts.band_threshold) b.q.push_back(q), b.gain.push_back(g);
  }
  if (b.q.empty() || f0 >= 0.5 / b.layout.dt)
    throw InputError("--method pf: pf.wavelength " + std::to_string(b.lambda) +
                     " m is not resolved by the capture's bins (needs > 2 bin widths)");
  return b;
}

void phasor_wall_fields(const PhasorBand& pb, const fft::cfloat* spec, fft::cfloat* field) {
  const ConfocalLayout& L = pb.layout;
  const int nx = L.nx, ny = L.ny, px = 2 * nx, py = 2 * ny, kc = L.m / 2 + 1;
  const int nq = int(pb.q.size());
  const double pi = std::numbers::pi;
  const std::size_t plane = std::size_t(px) * py;
  tbb::parallel_for(0, nq, [&](int b) {
    fft::cfloat* F = field + b * plane;
    std::fill(F, F + plane, fft::cfloat{});
    const std::complex<float> shift(std::polar(pb.gain[b], -pi * pb.q[b] * pb.df * L.dt));
    for (int ix = 0; ix < nx; ++ix)
      for (int iy = 0; iy < ny; ++iy)
        F[std::size_t(ix) * py + iy] = shift * spec[(std::size_t(ix) * ny + iy) * kc + pb.q[b]];
  });
  fft::dft({{px, py, py}, {py, 1, 1}}, {{nq, std::ptrdiff_t(plane), std::ptrdiff_t(plane)}},
           fft::Direction::Forward, field, field);
}

}  // namespace detail

namespace {

constexpr int kLanes = 8;   // independent phase recurrences (one SIMD register of floats)
constexpr int kBlockY = 8;  // ky columns accumulated together (contiguous writes per plane)

// acc[iz] += a exp(i kappa z_iz) for iz < planes, z_iz = z0 + iz dz: a phase recurrence in
// kLanes interleaved chains (phi_{iz + 8} = phi_iz exp(i 8 kappa dz)) so that it vectorises; the
// chain seeds come from double precision.
__attribute__((target_clones("arch=x86-64-v3", "default"))) void accumulate_planes(
    std::complex<double> a, double kappa, double z0, double dz, int planes,
    float* __restrict acc_re, float* __restrict acc_im) {
  float pr[kLanes], pi[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    const std::complex<double> p = a * std::polar(1.0, kappa * (z0 + l * dz));
    pr[l] = float(p.real());
    pi[l] = float(p.imag());
  }
  const std::complex<double> s8d = std::polar(1.0, kappa * kLanes * dz);
  const float sr = float(s8d.real()), si = float(s8d.imag());
  const int full = planes / kLanes;
  for (int b = 0; b < full; ++b) {
    float* re = acc_re + b * kLanes;
    float* im = acc_im + b * kLanes;
    for (int l = 0; l < kLanes; ++l) {
      re[l] += pr[l];
      im[l] += pi[l];
      const float nr = pr[l] * sr - pi[l] * si;
      pi[l] = pr[l] * si + pi[l] * sr;
      pr[l] = nr;
    }
  }
  for (int l = 0; l < planes - full * kLanes; ++l) {
    acc_re[full * kLanes + l] += pr[l];
    acc_im[full * kLanes + l] += pi[l];
  }
}

}  // namespace

Volume phasor_reconstruct(const Capture& prepared, const PhasorOptions& opts) {
  // Single-laser and exhaustive captures: the original non-confocal formulation.
  if (!prepared.confocal()) return detail::phasor_reconstruct_pairs(prepared, opts);
  // 1. Frequencies f_q = q / (K dt) (cycles per metre of path) inside P's band.
  const detail::PhasorBand pb =
      detail::phasor_band(opts, confocal_layout(prepared, "pf"),
                          [&](int m) { return confocal_layout(prepared, "pf", m); });
  const ConfocalLayout& L = pb.layout;
  const int nx = L.nx, ny = L.ny, K = L.m, px = 2 * nx, py = 2 * ny;
  const int nz = L.j1 - L.j0;
  const double pi = std::numbers::pi;
  const int nq = int(pb.q.size());

  // Time spectra of the (weighted) histograms.
  const int kc = K / 2 + 1;
  fft::Buffer<float> hist(std::size_t(nx) * ny * K);
  fft::Buffer<fft::cfloat> spec(std::size_t(nx) * ny * kc);
  const std::vector<float> weight = depth_weights(K, opts.falloff);
  tbb::parallel_for(0, nx, [&](int ix) {
    for (int iy = 0; iy < ny; ++iy) {
      float* h = hist.data() + (std::size_t(ix) * ny + iy) * K;
      aligned_histogram(prepared, L, ix, iy, h);
      for (int j = 0; j < K; ++j) h[j] *= weight[j];
    }
  });
  fft::r2c({{K, 1, 1}}, {{nx * ny, K, kc}}, hist.data(), spec.data());

  // The wall fields A_q(x'), zero-padded, and their 2-D FFTs.
  const std::size_t plane = std::size_t(px) * py;
  fft::Buffer<fft::cfloat> field(std::size_t(nq) * plane);
  detail::phasor_wall_fields(pb, spec.data(), field.data());

  // 2-3. Angular-spectrum propagation to every depth plane, summed over frequencies:
  // U(kx, ky, z) = sum_q A_q(kx, ky) exp(i z kappa_q), kappa_q = sqrt(K_q^2 - |2 pi u|^2),
  // K_q = 4 pi f_q. Band limit: a spatial frequency u along x is the local frequency of the
  // kernel exp(i K R) at lateral offset d with u = 2 f d / R; offsets up to D = nx dx fit in the
  // padded window, so u is kept while z^2 < D^2 (1 / (lambda_q u)^2 - 1), lambda_q = 1 / (2 f_q).
  const double dz = L.dt / 2, z0 = (L.j0 + 0.5) * dz;
  const double Dx = nx * L.dx, Dy = ny * L.dy;
  fft::Buffer<fft::cfloat> U(std::size_t(nz) * plane);
  const int blocks_y = (py + kBlockY - 1) / kBlockY;
  tbb::parallel_for(0, px * blocks_y, [&](int task) {
    const int kx = task / blocks_y, ky0 = (task % blocks_y) * kBlockY;
    const int ky1 = std::min(py, ky0 + kBlockY);
    std::vector<float> acc(std::size_t(2) * kBlockY * nz, 0.0f);
    const double ux = (kx <= nx ? kx : kx - px) / (px * L.dx);
    for (int ky = ky0; ky < ky1; ++ky) {
      const double uy = (ky <= ny ? ky : ky - py) / (py * L.dy);
      float* re = acc.data() + std::size_t(2) * (ky - ky0) * nz;
      float* im = re + nz;
      for (int b = 0; b < nq; ++b) {
        const double f = pb.q[b] * pb.df, lam = 1.0 / (2.0 * f);
        const double Kq = 4.0 * pi * f;
        const double k2 = Kq * Kq - 4.0 * pi * pi * (ux * ux + uy * uy);
        if (k2 <= 0.0) continue;  // evanescent
        double zmax2 = 1e300;
        if (ux != 0.0) zmax2 = std::min(zmax2, Dx * Dx * (1.0 / (lam * lam * ux * ux) - 1.0));
        if (uy != 0.0) zmax2 = std::min(zmax2, Dy * Dy * (1.0 / (lam * lam * uy * uy) - 1.0));
        if (zmax2 <= 0.0) continue;
        const double zmax = std::sqrt(zmax2);
        // Clamped as a double: zmax is up to 1e150 (the sentinel's root, at ux = uy = 0), whose
        // cast to int is undefined behaviour (UBSan, docs/reliability.md).
        const double reach = std::ceil((zmax - z0) / dz);
        const int planes = reach >= nz ? nz : reach <= 0.0 ? 0 : int(reach);
        if (planes == 0) continue;
        const std::complex<double> a(field[b * plane + std::size_t(kx) * py + ky]);
        accumulate_planes(a, std::sqrt(k2), z0, dz, planes, re, im);
      }
    }
    for (int iz = 0; iz < nz; ++iz) {
      fft::cfloat* u = U.data() + iz * plane + std::size_t(kx) * py;
      for (int ky = ky0; ky < ky1; ++ky) {
        const float* re = acc.data() + std::size_t(2) * (ky - ky0) * nz;
        u[ky] = fft::cfloat(re[iz], re[nz + iz]);
      }
    }
  });

  // Inverse 2-D FFT of every plane, pruned to the data rectangle (x first, then y for ix < nx).
  fft::dft({{px, py, py}}, {{nz, std::ptrdiff_t(plane), std::ptrdiff_t(plane)}, {py, 1, 1}},
           fft::Direction::Backward, U.data(), U.data());
  fft::dft({{py, 1, 1}}, {{nz, std::ptrdiff_t(plane), std::ptrdiff_t(plane)}, {nx, py, py}},
           fft::Direction::Backward, U.data(), U.data());

  Volume V = make_layout_volume(L);
  tbb::parallel_for(0, nx, [&](int ix) {
    for (int iy = 0; iy < ny; ++iy) {
      float* out = V.data.data() + V.index(ix, iy, 0);
      for (int iz = 0; iz < nz; ++iz) out[iz] = std::abs(U[iz * plane + std::size_t(ix) * py + iy]);
    }
  });
  normalize_volume(V);
  return V;
}

}  // namespace ellipsis
