// The spread subset (core/spread_subset.h): distinct indices, as many as asked (at most all),
// and spread: every eighth of a 64 x 64 scan's rows and columns holds some of 64 picks.
#include <gtest/gtest.h>

#include <set>

#include "ellipsis/core/spread_subset.h"

namespace ellipsis {
namespace {

TEST(SpreadSubset, DistinctAndSpreadOverRowsAndColumns) {
  const std::vector<std::size_t> s = spread_subset(4096, 64);
  ASSERT_EQ(s.size(), 64u);
  EXPECT_EQ(std::set<std::size_t>(s.begin(), s.end()).size(), 64u);
  std::set<std::size_t> row_eighths, col_eighths;
  for (std::size_t i : s) {
    ASSERT_LT(i, 4096u);
    row_eighths.insert(i / 64 / 8);
    col_eighths.insert(i % 64 / 8);
  }
  EXPECT_EQ(row_eighths.size(), 8u);
  EXPECT_EQ(col_eighths.size(), 8u);
  // Asking for more than there are gives all of them once.
  const std::vector<std::size_t> all = spread_subset(5, 9);
  EXPECT_EQ(std::set<std::size_t>(all.begin(), all.end()), (std::set<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(spread_subset(0, 3).empty());
}

}  // namespace
}  // namespace ellipsis
