#include "ellipsis/recon/lct.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include "ellipsis/recon/confocal_layout.h"
#include "ellipsis/recon/fft_padded.h"
#include "ellipsis/recon/lct_psf.h"
#include "ellipsis/recon/lct_resampling.h"

namespace ellipsis {

LctOptions default_lct_options(const std::string& source_format) {
  LctOptions o;
  if (source_format == "stanford") {
    o.falloff = DepthWeight::Z2;
    o.snr = 0.8;
  }
  return o;
}

void parse_lct_options(const ConfigNode& node, LctOptions& opts) {
  const std::string f =
      node.get_choice("falloff", depth_weight_name(opts.falloff), {"none", "z2", "z4"});
  opts.falloff = parse_depth_weight(f);
  opts.snr = node.get_double("snr", opts.snr, 1e-12, 1e12);
  node.reject_unread_keys();
}

namespace {

// The folded Wiener filter conj(F) / (|F|^2 + 1/snr) of the cone PSF (lct_psf.h). It depends only
// on the grid and the SNR, so, like the FFT plans, the last one is kept for the next
// reconstruction of the same shape (computing it is ~40% of a 64 x 64 x 512 solve).
struct WienerKey {
  int nx, ny, m;
  double cx, cy, snr;
  bool operator==(const WienerKey&) const = default;
};

std::shared_ptr<const fft::Buffer<fft::cfloat>> wiener_filter(const WienerKey& key) {
  static std::mutex mutex;
  static WienerKey cached_key{};
  static std::shared_ptr<const fft::Buffer<fft::cfloat>> cached;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (cached && cached_key == key) return cached;
  }
  auto W = std::make_shared<fft::Buffer<fft::cfloat>>(
      lct_psf_spectrum(key.nx, key.ny, key.m, key.cx, key.cy));
  const float inv_snr = float(1.0 / key.snr);
  fft::cfloat* w = W->data();
  tbb::parallel_for(std::size_t(0), W->size(), [&](std::size_t i) {
    const fft::cfloat F = w[i];
    w[i] = std::conj(F) / (std::norm(F) + inv_snr);
  });
  std::lock_guard<std::mutex> lock(mutex);
  cached_key = key;
  cached = W;
  return cached;
}

}  // namespace

Volume lct_reconstruct(const Capture& prepared, const LctOptions& opts) {
  const ConfocalLayout L = confocal_layout(prepared, "lct");
  const int nx = L.nx, ny = L.ny, m = L.m;
  const LctResampling A(m);

  // 1-2: weighted, resampled histograms into the padded transform's columns.
  const std::vector<float> weight = depth_weights(m, opts.falloff);
  PaddedSpectrum P(nx, ny, m);
  tbb::parallel_for(0, nx, [&](int ix) {
    std::vector<float> h(m);
    for (int iy = 0; iy < ny; ++iy) {
      aligned_histogram(prepared, L, ix, iy, h.data());
      for (int j = 0; j < m; ++j) h[j] *= weight[j];
      A.apply(h.data(), P.column(ix, iy));
    }
  });

  // 3.
  P.forward();

  // 4: Wiener filter from the folded PSF spectrum (even in kx and ky).
  const double slope = 4.0 / (double(m) * L.dt * L.dt);
  const auto W = wiener_filter({nx, ny, m, slope * L.dx * L.dx, slope * L.dy * L.dy, opts.snr});
  const int mc = m + 1;
  fft::cfloat* S = P.spectrum();
  tbb::parallel_for(0, P.px(), [&](int kx) {
    const int fx = std::min(kx, P.px() - kx);
    for (int ky = 0; ky < P.py(); ++ky) {
      const int fy = std::min(ky, P.py() - ky);
      const fft::cfloat* w = W->data() + (std::size_t(fx) * (ny + 1) + fy) * mc;
      fft::cfloat* s = S + P.spectrum_index(kx, ky, 0);
      for (int kt = 0; kt < mc; ++kt) s[kt] *= w[kt];
    }
  });

  // 5.
  P.inverse_xy();
  P.inverse_t_real();
  Volume V = make_layout_volume(L);
  tbb::parallel_for(0, nx, [&](int ix) {
    std::vector<float> z(m);
    for (int iy = 0; iy < ny; ++iy) {
      A.apply_transpose(P.column(ix, iy), z.data());
      float* out = V.data.data() + V.index(ix, iy, 0);
      for (int j = L.j0; j < L.j1; ++j) out[j - L.j0] = std::max(z[j], 0.0f);
    }
  });
  normalize_volume(V);
  return V;
}

}  // namespace ellipsis
