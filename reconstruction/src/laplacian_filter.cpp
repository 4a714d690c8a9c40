#include "ellipsis/recon/laplacian_filter.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ellipsis {

void parse_laplacian_filter_options(const ConfigNode& node, LaplacianFilterOptions& opts) {
  const std::string fallback = opts.kind == FilterKind::Laplacian ? "laplacian" : "log";
  const std::string kind = node.get_choice("filter", fallback, {"laplacian", "log"});
  opts.kind = kind == "laplacian" ? FilterKind::Laplacian : FilterKind::LaplacianOfGaussian;
  opts.sigma = node.get_double("sigma", opts.sigma, 0.25, 16.0);
  node.reject_unread_keys();
}

namespace {

// A (2h+1)^3 kernel holding the NEGATED Laplacian (a bright blob filters to a positive peak).
struct Kernel3 {
  int h = 1;
  std::vector<double> w;  // index ((i + h) * n + (j + h)) * n + (k + h), n = 2h + 1
  double at(int i, int j, int k) const {
    const int n = 2 * h + 1;
    return w[(std::size_t(i + h) * n + (j + h)) * n + (k + h)];
  }
};

Kernel3 make_kernel(const LaplacianFilterOptions& opts) {
  Kernel3 K;
  if (opts.kind == FilterKind::Laplacian) {
    // 7-point stencil of the discrete Laplacian: centre -6, face neighbours +1.
    K.h = 1;
    K.w.assign(27, 0.0);
    auto set = [&](int i, int j, int k, double v) {
      K.w[((i + 1) * 3 + (j + 1)) * 3 + (k + 1)] = v;
    };
    set(0, 0, 0, 6.0);
    for (int d : {-1, 1}) {
      set(d, 0, 0, -1.0);
      set(0, d, 0, -1.0);
      set(0, 0, d, -1.0);
    }
    return K;
  }
  // Sampled 3-D Laplacian of Gaussian, LoG(r) ~ (r^2 - 3 s^2) / s^4 exp(-r^2 / 2 s^2), made
  // zero-sum by removing its mean over the support (as the Stanford code does), negated.
  const double s = opts.sigma;
  K.h = std::max(1, int(std::ceil(2.0 * s)));
  const int n = 2 * K.h + 1;
  K.w.resize(std::size_t(n) * n * n);
  double sum = 0.0;
  for (int i = -K.h; i <= K.h; ++i)
    for (int j = -K.h; j <= K.h; ++j)
      for (int k = -K.h; k <= K.h; ++k) {
        const double r2 = double(i * i + j * j + k * k);
        const double v = -(r2 - 3.0 * s * s) / (s * s * s * s) * std::exp(-r2 / (2.0 * s * s));
        K.w[(std::size_t(i + K.h) * n + (j + K.h)) * n + (k + K.h)] = v;
        sum += v;
      }
  for (double& v : K.w) v -= sum / double(K.w.size());
  return K;
}

}  // namespace

void laplacian_filter(Volume& volume, const LaplacianFilterOptions& opts) {
  const Kernel3 K = make_kernel(opts);
  const int nx = volume.nx(), ny = volume.ny(), nz = volume.nz(), h = K.h;
  std::vector<float> out(volume.data.size(), 0.0f);
  // Direct "same"-size convolution (the kernel is symmetric, so correlation and convolution
  // agree). 125 taps at sigma 1: ~33 M multiply-adds for 64^3, no FFT needed. Borders replicate
  // the edge voxels rather than padding with zeros (MATLAB convn's 'same'): a backprojection is
  // far from zero at the volume's faces, and a zero pad would turn every face into a bright
  // artificial edge.
  tbb::parallel_for(0, nx, [&](int ix) {
    for (int iy = 0; iy < ny; ++iy) {
      for (int iz = 0; iz < nz; ++iz) {
        double acc = 0.0;
        for (int i = -h; i <= h; ++i) {
          const int x = std::clamp(ix + i, 0, nx - 1);
          for (int j = -h; j <= h; ++j) {
            const int y = std::clamp(iy + j, 0, ny - 1);
            const float* col = volume.data.data() + volume.index(x, y, 0);
            for (int k = -h; k <= h; ++k) acc += K.at(i, j, k) * col[std::clamp(iz + k, 0, nz - 1)];
          }
        }
        out[volume.index(ix, iy, iz)] = float(acc);
      }
    }
  });
  const float peak = out.empty() ? 0.0f : *std::max_element(out.begin(), out.end());
  const float scale = peak > 0.0f && std::isfinite(peak) ? 1.0f / peak : 0.0f;
  for (float& v : out) v = std::max(v * scale, 0.0f);
  volume.data = std::move(out);
}

}  // namespace ellipsis
