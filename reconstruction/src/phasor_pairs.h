// Private to phasor.cpp: the phasor-field reconstruction of single-laser and exhaustive captures,
// and the phasor wave's band that both formulations use.
#pragma once

#include <functional>
#include <vector>

#include "ellipsis/io/capture.h"
#include "ellipsis/recon/confocal_layout.h"
#include "ellipsis/recon/fft.h"
#include "ellipsis/recon/phasor.h"
#include "ellipsis/recon/volume.h"

namespace ellipsis::detail {

// The phasor wave P (a gaussian-windowed sinusoid of wavelength lambda, sigma = cycles lambda / 6)
// on a capture's time axis: the layout padded so that the circular convolution with P does not
// wrap (P spans +-3 sigma), and the frequencies f_q = q df, df = 1 / (K dt), with
// P-hat(f_q) / its peak >= band_threshold.
struct PhasorBand {
  ConfocalLayout layout;     // padded to K = layout.m bins
  double lambda = 0.0;       // metres
  double df = 0.0;           // cycles per metre of path
  std::vector<int> q;        // the band's frequency indices
  std::vector<double> gain;  // P-hat(f_q) / its peak
};
// `unpadded`: the layout of the capture's own bins; `padded(m)`: the same layout with m bins.
// InputError if the wavelength is not resolved by the bins.
PhasorBand phasor_band(const PhasorOptions& opts, const ConfocalLayout& unpadded,
                       const std::function<ConfocalLayout(int)>& padded);

// The wall fields A_q(x') = P-hat(f_q) exp(-i pi f_q dt) H-hat(x', f_q) of the band (bin j's
// centre lies at (j + 0.5) dt), zero-padded to 2nx x 2ny, and their 2-D FFTs. `spec`: the time
// spectra of the layout's nx x ny histograms (K / 2 + 1 each); `field`: q.size() planes.
void phasor_wall_fields(const PhasorBand& band, const fft::cfloat* spec, fft::cfloat* field);

Volume phasor_reconstruct_pairs(const Capture& prepared, const PhasorOptions& opts);

}  // namespace ellipsis::detail
