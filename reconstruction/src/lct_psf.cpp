#include "ellipsis/recon/lct_psf.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <complex>
#include <numbers>

namespace ellipsis {

int lct_psf_bin(int a, int b, int m, double cx, double cy) {
  const double v = cx * double(a) * a + cy * double(b) * b;
  const double u = std::nearbyint(v);
  return u < 2.0 * m ? int(u) : -1;
}

fft::Buffer<fft::cfloat> lct_psf_spectrum(int nx, int ny, int m, double cx, double cy) {
  const int na = nx + 1, nb = ny + 1, mc = m + 1;
  fft::Buffer<fft::cfloat> F(std::size_t(na) * nb * mc);

  // Normalisation: entries on the periodic grid; offsets 0 and n appear once, others twice.
  double count = 0.0;
  for (int a = 0; a < na; ++a)
    for (int b = 0; b < nb; ++b)
      if (lct_psf_bin(a, b, m, cx, cy) >= 0)
        count += (a == 0 || a == nx ? 1.0 : 2.0) * (b == 0 || b == ny ? 1.0 : 2.0);
  const double amp = count > 0 ? 1.0 / std::sqrt(count) : 0.0;

  // DFT along v of a delta at u0: exp(-2 pi i kt u0 / (2m)), by recurrence in double precision.
  tbb::parallel_for(0, na, [&](int a) {
    for (int b = 0; b < nb; ++b) {
      fft::cfloat* col = F.data() + (std::size_t(a) * nb + b) * mc;
      const int u0 = lct_psf_bin(a, b, m, cx, cy);
      if (u0 < 0) {
        std::fill(col, col + mc, fft::cfloat{});
        continue;
      }
      const std::complex<double> step = std::polar(1.0, -std::numbers::pi * u0 / m);
      std::complex<double> p = amp;
      for (int kt = 0; kt < mc; ++kt, p *= step) col[kt] = fft::cfloat(p);
    }
  });

  // 2-D DCT-I over (a, b) of the real and imaginary parts (interleaved floats, stride 2 apart).
  const std::ptrdiff_t fb = 2 * std::ptrdiff_t(mc), fa = fb * nb;
  float* f = reinterpret_cast<float*>(F.data());
  fft::dct1({{na, fa, fa}, {nb, fb, fb}}, {{int(fb), 1, 1}}, f, f);
  return F;
}

}  // namespace ellipsis
