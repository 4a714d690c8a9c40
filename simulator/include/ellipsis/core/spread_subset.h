// A small subset of the indices [0, count) spread over all of them, for timing or calibrating
// on a few items instead of all: golden-ratio steps from the middle (frac(0.5 + i / phi)), so a
// row-major scan's subset covers its rows and columns alike. Deterministic.
#pragma once

#include <cstddef>
#include <vector>

namespace ellipsis {

// min(n, count) distinct indices of [0, count), in the order drawn.
std::vector<std::size_t> spread_subset(std::size_t count, std::size_t n);

}  // namespace ellipsis
