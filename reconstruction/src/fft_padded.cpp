#include "ellipsis/recon/fft_padded.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace ellipsis {

using fft::Dim;

PaddedSpectrum::PaddedSpectrum(int nx, int ny, int m)
    : m_nx(nx),
      m_ny(ny),
      m_m(m),
      m_spectrum(std::size_t(2 * nx) * (2 * ny) * (m + 1)),
      m_real(std::size_t(nx) * ny * 2 * m) {}

void PaddedSpectrum::forward() {
  const std::ptrdiff_t mc = this->mc(), py = this->py(), m2 = 2 * m_m;
  fft::cfloat* S = m_spectrum.data();
  // Zero padding in t, and the spectrum cells the r2c below does not write.
  tbb::parallel_for(0, px(), [&](int kx) {
    if (kx < m_nx) {
      for (int iy = 0; iy < m_ny; ++iy) std::fill(column(kx, iy) + m_m, column(kx, iy) + m2, 0.0f);
      std::fill(S + spectrum_index(kx, m_ny, 0), S + spectrum_index(kx + 1, 0, 0), fft::cfloat{});
    } else {
      std::fill(S + spectrum_index(kx, 0, 0), S + spectrum_index(kx + 1, 0, 0), fft::cfloat{});
    }
  });
  fft::r2c({{int(m2), 1, 1}}, {{m_nx, m_ny * m2, py * mc}, {m_ny, m2, mc}}, m_real.data(), S);
  fft::dft({{int(py), mc, mc}}, {{m_nx, py * mc, py * mc}, {int(mc), 1, 1}},
           fft::Direction::Forward, S, S);
  fft::dft({{px(), py * mc, py * mc}}, {{int(py * mc), 1, 1}}, fft::Direction::Forward, S, S);
}

void PaddedSpectrum::inverse_xy() {
  const std::ptrdiff_t mc = this->mc(), py = this->py();
  fft::cfloat* S = m_spectrum.data();
  fft::dft({{px(), py * mc, py * mc}}, {{int(py * mc), 1, 1}}, fft::Direction::Backward, S, S);
  fft::dft({{int(py), mc, mc}}, {{m_nx, py * mc, py * mc}, {int(mc), 1, 1}},
           fft::Direction::Backward, S, S);
}

void PaddedSpectrum::inverse_t_real() {
  const std::ptrdiff_t mc = this->mc(), py = this->py(), m2 = 2 * m_m;
  fft::c2r({{int(m2), 1, 1}}, {{m_nx, py * mc, m_ny * m2}, {m_ny, mc, m2}}, m_spectrum.data(),
           m_real.data());
}

}  // namespace ellipsis
