#include "detect/grid/bresenham.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

namespace lookout::grid {
namespace {

std::vector<std::pair<int, int>> Trace(int x0, int y0, int x1, int y1) {
  std::vector<std::pair<int, int>> cells;
  TraceLine(x0, y0, x1, y1, [&](int x, int y) {
    cells.emplace_back(x, y);
    return true;
  });
  return cells;
}

}  // namespace

TEST(BresenhamTest, CoversExactlyTheExpectedCells) {
  using C = std::vector<std::pair<int, int>>;
  EXPECT_EQ(Trace(0, 0, 3, 0), (C{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
  EXPECT_EQ(Trace(0, 0, 0, -2), (C{{0, 0}, {0, -1}, {0, -2}}));
  EXPECT_EQ(Trace(0, 0, 3, 3), (C{{0, 0}, {1, 1}, {2, 2}, {3, 3}}));
  EXPECT_EQ(Trace(0, 0, 5, 2), (C{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}, {5, 2}}));
  EXPECT_EQ(Trace(2, 2, 2, 2), (C{{2, 2}}));
}

TEST(BresenhamTest, EveryOctantIsEightConnectedAndCloseToTheLine) {
  for (int ex = -7; ex <= 7; ++ex)
    for (int ey = -7; ey <= 7; ++ey) {
      const auto cells = Trace(0, 0, ex, ey);
      ASSERT_EQ(cells.size(), static_cast<size_t>(std::max(std::abs(ex), std::abs(ey)) + 1));
      EXPECT_EQ(cells.front(), std::make_pair(0, 0));
      EXPECT_EQ(cells.back(), std::make_pair(ex, ey));
      const double len = std::hypot(ex, ey);
      for (size_t i = 1; i < cells.size(); ++i) {
        EXPECT_LE(std::abs(cells[i].first - cells[i - 1].first), 1);
        EXPECT_LE(std::abs(cells[i].second - cells[i - 1].second), 1);
        if (len > 0) {  // distance of the cell centre from the ideal line
          EXPECT_LE(std::abs(ex * cells[i].second - ey * cells[i].first) / len, 0.5 + 1e-9);
        }
      }
    }
}

TEST(BresenhamTest, StopsWhenTheVisitorSaysSo) {
  int n = 0;
  TraceLine(0, 0, 100, 0, [&](int, int) { return ++n < 5; });
  EXPECT_EQ(n, 5);
}

}  // namespace lookout::grid
