// A spread subset of indices (core/spread_subset.h).
#include "ellipsis/core/spread_subset.h"

#include <algorithm>
#include <cmath>

namespace ellipsis {

namespace {
constexpr double kInverseGoldenRatio = 0.6180339887498949;
}  // namespace

std::vector<std::size_t> spread_subset(std::size_t count, std::size_t n) {
  std::vector<std::size_t> out;
  n = std::min(n, count);
  out.reserve(n);
  std::vector<char> taken(count, 0);
  // The steps' fractional parts are distinct, so every index is reached: the loop ends.
  for (std::size_t i = 0; out.size() < n; ++i) {
    const double g = std::fmod(0.5 + double(i) * kInverseGoldenRatio, 1.0);
    const std::size_t b = std::min(count - 1, std::size_t(g * double(count)));
    if (taken[b]) continue;
    taken[b] = 1;
    out.push_back(b);
  }
  return out;
}

}  // namespace ellipsis
