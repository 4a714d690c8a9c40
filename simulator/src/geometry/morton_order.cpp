// Points along a Morton curve (morton_order.h).
#include "ellipsis/geometry/morton_order.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace ellipsis {

MortonOrder::MortonOrder(int max_bits) : m_max_bits(max_bits) {
  if (max_bits < 1 || max_bits > 10)
    throw std::invalid_argument("MortonOrder: max_bits in [1, 10]");
}

std::uint32_t MortonOrder::code(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits) {
  std::uint32_t c = 0;
  for (int b = bits - 1; b >= 0; --b)
    c = (c << 3) | (((x >> b) & 1u) << 2) | (((y >> b) & 1u) << 1) | ((z >> b) & 1u);
  return c;
}

const std::vector<std::uint32_t>& MortonOrder::order(const Vec3* points, std::size_t n) {
  m_order.resize(n);
  if (n == 0) return m_order;
  Vec3 lo = points[0], hi = lo;
  for (std::size_t i = 1; i < n; ++i) {
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  int bits = 1;
  while (bits < m_max_bits && (std::size_t(1) << (3 * bits)) < n) ++bits;
  const std::uint32_t last = (1u << bits) - 1u;
  // A point's cell along each axis: its offset in the box in cells, the far face in the last.
  Vec3 scale;
  for (int a = 0; a < 3; ++a) scale[a] = hi[a] > lo[a] ? double(last + 1) / (hi[a] - lo[a]) : 0.0;
  m_key.resize(n);
  m_cell_start.assign(std::size_t(1) << (3 * bits), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = (points[i] - lo).cwiseProduct(scale);
    const auto cell = [&](int a) { return std::min(last, std::uint32_t(q[a])); };
    m_key[i] = code(cell(0), cell(1), cell(2), bits);
    ++m_cell_start[m_key[i]];
  }
  std::exclusive_scan(m_cell_start.begin(), m_cell_start.end(), m_cell_start.begin(), 0u);
  for (std::size_t i = 0; i < n; ++i) m_order[m_cell_start[m_key[i]]++] = std::uint32_t(i);
  return m_order;
}

}  // namespace ellipsis
