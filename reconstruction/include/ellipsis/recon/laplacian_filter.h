// The "filtered" of filtered backprojection (Velten et al. 2012: a second derivative of the heat
// map; Stanford nlos-fk alg 0: a zero-sum 3-D Laplacian of Gaussian, 5x5x5, sigma 1 voxel), then
// negated so that a bright surface stays positive, normalised to a maximum of 1 and clamped at 0.
#pragma once

#include "ellipsis/core/config_node.h"
#include "ellipsis/recon/volume.h"

namespace ellipsis {

enum class FilterKind { Laplacian, LaplacianOfGaussian };

struct LaplacianFilterOptions {
  FilterKind kind = FilterKind::LaplacianOfGaussian;
  double sigma = 1.0;  // voxels (LoG only); kernel half-width = ceil(2 sigma)
};

// Reads the `fbp` section (keys: filter laplacian|log, sigma).
void parse_laplacian_filter_options(const ConfigNode& node, LaplacianFilterOptions& opts);

// In place: vol <- max(-(K * vol) / max(-(K * vol)), 0), K the zero-sum kernel ("same" size,
// edge voxels replicated beyond the borders). The discrete Laplacian is the 7-point stencil, the
// LoG is sampled and its mean removed so that it sums to zero (a constant volume filters to 0).
void laplacian_filter(Volume& volume, const LaplacianFilterOptions& opts);

}  // namespace ellipsis
