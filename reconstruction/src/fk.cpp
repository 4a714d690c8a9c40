#include "ellipsis/recon/fk.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "ellipsis/recon/fft.h"
#include "ellipsis/recon/confocal_layout.h"
#include "ellipsis/recon/fft_padded.h"

namespace ellipsis {

FkOptions default_fk_options(const std::string& /*source_format*/) {
  return FkOptions{};
}

void parse_fk_options(const ConfigNode& node, FkOptions& opts) {
  const std::string f =
      node.get_choice("falloff", depth_weight_name(opts.falloff), {"none", "z2", "z4"});
  opts.falloff = parse_depth_weight(f);
  opts.end_taper = node.get_double("end_taper", opts.end_taper, 0.0, 0.5);
  node.reject_unread_keys();
}

namespace {

// The far-range artifact. Migration takes the recorded field as zero after the capture's last
// bin. A field that has not died out by then ends in a step there, and a step that is coherent
// across the scan is, to f-k, the echo of a plane reflector: it comes back as a bright sheet at
// the last depth. The amplitude transform makes every laterally uniform level such a field: a
// constant background b (ambient light, dark counts, the bias of sqrt on noisy counts) becomes
// the ramp (t/T) sqrt(b), largest where the axis ends. On a synthetic 32 x 32 x 1024 capture
// (16 ps bins) with one patch at 1.18 m and a noiseless background of a tenth of its peak, the
// brightest voxel sat on the last depth (2.456 m); with Poisson noise on the same counts the
// last depth held 0.6 of the peak, and a patch at 2.42 m without any background left 0.19 there
// (its echoes at the scan's edge run past the end). Zero padding, the Stolt reads (they stop at
// the Nyquist bin) and the Jacobian at kz = 0 were all right: without a background every depth
// up to the end was found to a voxel. The cure is the one seismic migration uses on truncated
// traces: taper the field to zero over the last bins of the axis (a raised cosine), so that it
// ends smoothly. With 1/16 of the axis the three cases peak at the patch and leave 0.019, 0.015
// and 0.005 of the peak on the last depth (tests/recon/test_fk.cpp).
void taper_end(float* column, const ConfocalLayout& L, double fraction) {
  const int n = int(std::lround(fraction * (L.j1 - L.j0)));
  for (int k = 0; k < n; ++k) {
    const double u = (k + 0.5) / n;  // 0 at the last bin
    column[L.j1 - 1 - k] *= float(0.5 - 0.5 * std::cos(std::numbers::pi * u));
  }
}

// Signed frequency index of DFT bin k of length n.
inline int signed_index(int k, int n) {
  return k <= n / 2 ? k : k - n;
}

}  // namespace

Volume fk_reconstruct(const Capture& prepared, const FkOptions& opts) {
  const ConfocalLayout L = confocal_layout(prepared, "fk");
  const int nx = L.nx, ny = L.ny, m = L.m;

  // 1.
  const std::vector<float> weight = depth_weights(m, opts.falloff);
  PaddedSpectrum P(nx, ny, m);
  tbb::parallel_for(0, nx, [&](int ix) {
    for (int iy = 0; iy < ny; ++iy) {
      float* col = P.column(ix, iy);
      aligned_histogram(prepared, L, ix, iy, col);
      for (int j = 0; j < m; ++j) col[j] = std::sqrt(std::max(col[j], 0.0f) * weight[j]);
      taper_end(col, L, opts.end_taper);
    }
  });

  // 2.
  P.forward();

  // 3-4, in place per (kx, ky) column: output bin j reads input bins >= j (f >= kz), so an
  // ascending sweep never reads what it has overwritten. In bin units of the padded t-axis
  // (spacing 1 / (2m dtau) = 1 / (m dt) per metre of depth): f = sqrt(j^2 + T^2 (ux^2 + uy^2)),
  // T = m dt, ux = kx / (2 nx dx) cycles per metre.
  const double T = m * L.dt;
  const double sx = T / (P.px() * L.dx), sy = T / (P.py() * L.dy);
  fft::cfloat* S = P.spectrum();
  tbb::parallel_for(0, P.px(), [&](int kx) {
    const double ax = sx * signed_index(kx, P.px());
    for (int ky = 0; ky < P.py(); ++ky) {
      const double ay = sy * signed_index(ky, P.py());
      const double lateral = ax * ax + ay * ay;
      fft::cfloat* s = S + P.spectrum_index(kx, ky, 0);
      s[0] = 0.0f;  // kz = 0: Jacobian 0
      for (int j = 1; j < m; ++j) {
        const double f = std::sqrt(double(j) * j + lateral);
        const int i = int(f);
        fft::cfloat value = 0.0f;
        if (i < m) {
          const float w = float(f - i);
          value = ((1.0f - w) * s[i] + w * s[i + 1]) * float(j / f);
        }
        s[j] = value;
      }
      s[m] = 0.0f;  // the Nyquist bin belongs to both signs: dropped (kz > 0 only)
    }
  });

  // 5. Inverse along x and y on the padded grid, then along z per data column: the kz >= 0
  // half, zero-extended to 2m, complex inverse DFT (the result is analytic in z), |.|^2.
  P.inverse_xy();
  Volume V = make_layout_volume(L);
  const std::ptrdiff_t m2 = 2 * std::ptrdiff_t(m);
  tbb::parallel_for(0, nx, [&](int ix) {
    fft::Buffer<fft::cfloat> col(std::size_t(ny) * m2);
    for (int iy = 0; iy < ny; ++iy) {
      const fft::cfloat* s = S + P.spectrum_index(ix, iy, 0);
      fft::cfloat* c = col.data() + std::size_t(iy) * m2;
      std::copy(s, s + m, c);
      std::fill(c + m, c + m2, fft::cfloat{});
    }
    fft::dft({{int(m2), 1, 1}}, {{ny, m2, m2}}, fft::Direction::Backward, col.data(), col.data(),
             1);
    for (int iy = 0; iy < ny; ++iy) {
      const fft::cfloat* c = col.data() + std::size_t(iy) * m2;
      float* out = V.data.data() + V.index(ix, iy, 0);
      for (int j = L.j0; j < L.j1; ++j) out[j - L.j0] = std::norm(c[j]);
    }
  });
  normalize_volume(V);
  return V;
}

}  // namespace ellipsis
