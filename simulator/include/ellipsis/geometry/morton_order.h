// Points in the order of a Morton (Z-order) curve: neighbours along the curve are neighbours in
// space. Occlusion rays from one origin, traced in this order of their end points, go to Embree
// as packets of rays that point nearly the same way (render/visibility_batch.h, the visibility
// guide).
#pragma once

#include <cstdint>
#include <vector>

#include "ellipsis/geometry/triangle.h"

namespace ellipsis {

class MortonOrder {
 public:
  // The curve's grid over the points' bounding box has about as many cells as there are points,
  // at most 8^max_bits (max_bits in [1, 10]).
  explicit MortonOrder(int max_bits);

  // The indices 0..n-1 of points[0..n) along the curve: a counting sort of the points' cells,
  // stable (the points of one cell keep their order), O(n + cells). The result lives until the
  // next call.
  const std::vector<std::uint32_t>& order(const Vec3* points, std::size_t n);

  // The Morton code of cell (x, y, z), each below 2^bits: their bits interleaved, highest first,
  // x the most significant of each triple.
  static std::uint32_t code(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits);

 private:
  int m_max_bits;
  std::vector<std::uint32_t> m_order, m_key, m_cell_start;
};

}  // namespace ellipsis
