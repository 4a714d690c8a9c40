// The Morton order (geometry/morton_order.h): a permutation; on a grid of cells, exactly the cells'
// codes in increasing order; stable within a cell; neighbours along the curve close in space.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "ellipsis/geometry/morton_order.h"

namespace ellipsis {
namespace {

TEST(MortonOrder, CodesInterleaveTheBitsHighestFirst) {
  EXPECT_EQ(MortonOrder::code(0, 0, 0, 3), 0u);
  EXPECT_EQ(MortonOrder::code(1, 0, 0, 1), 4u);  // x the most significant of each triple
  EXPECT_EQ(MortonOrder::code(0, 1, 0, 1), 2u);
  EXPECT_EQ(MortonOrder::code(0, 0, 1, 1), 1u);
  // x = 10b, y = 01b, z = 11b: triples (1,0,1) then (0,1,1) -> 101 011b.
  EXPECT_EQ(MortonOrder::code(2, 1, 3, 2), 0b101011u);
  EXPECT_EQ(MortonOrder::code(3, 3, 3, 2), 63u);
}

TEST(MortonOrder, SortsAGridsCellCentresByTheirCodes) {
  // 8^2 = 64 points, one at the centre of each cell of a 4 x 4 x 4 grid over their box (the
  // grid's cell count is the first power of 8 >= the points), shuffled: the order is the codes'.
  std::vector<Vec3> p;
  std::vector<std::uint32_t> code;
  for (std::uint32_t x = 0; x < 4; ++x)
    for (std::uint32_t y = 0; y < 4; ++y)
      for (std::uint32_t z = 0; z < 4; ++z) {
        p.push_back(Vec3(x + 0.5, y + 0.5, z + 0.5) * 0.25);  // box [0.125, 0.875]^3
        code.push_back(MortonOrder::code(x, y, z, 2));
      }
  std::vector<std::size_t> shuffle(p.size());
  std::iota(shuffle.begin(), shuffle.end(), 0);
  std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(3));
  std::vector<Vec3> q;
  std::vector<std::uint32_t> qcode;
  for (const std::size_t i : shuffle) {
    q.push_back(p[i]);
    qcode.push_back(code[i]);
  }
  MortonOrder curve(4);
  const std::vector<std::uint32_t>& order = curve.order(q.data(), q.size());
  ASSERT_EQ(order.size(), q.size());
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(qcode[order[i]], i);
}

TEST(MortonOrder, IsAStablePermutationWithNearNeighbours) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> p;
  for (int i = 0; i < 1000; ++i) p.push_back(Vec3(u(rng), 0.1 * u(rng), 3.0 + u(rng)));
  for (int i = 0; i < 24; ++i) p.push_back(p[7]);  // one cell with many points, in index order
  MortonOrder curve(4);
  const std::vector<std::uint32_t> order = curve.order(p.data(), p.size());
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  std::vector<std::uint32_t> copies;
  for (const std::uint32_t i : order)
    if (p[i] == p[7]) copies.push_back(i);
  EXPECT_TRUE(std::is_sorted(copies.begin(), copies.end()));
  // Consecutive points along the curve are far closer than consecutive indices (random points).
  double along = 0.0, by_index = 0.0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    along += (p[order[i]] - p[order[i - 1]]).norm();
    by_index += (p[i] - p[i - 1]).norm();
  }
  EXPECT_LT(along, 0.25 * by_index);
  // Degenerate input: no points, one point, every point equal (a flat box: identity).
  EXPECT_TRUE(curve.order(p.data(), 0).empty());
  EXPECT_EQ(curve.order(p.data(), 1), std::vector<std::uint32_t>{0});
  const std::vector<Vec3> same(5, Vec3(1, 2, 3));
  EXPECT_EQ(curve.order(same.data(), same.size()), (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
  EXPECT_THROW(MortonOrder(0), std::invalid_argument);
  EXPECT_THROW(MortonOrder(11), std::invalid_argument);
}

}  // namespace
}  // namespace ellipsis
