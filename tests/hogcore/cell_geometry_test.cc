#include "hogcore/cell_geometry.h"

#include <gtest/gtest.h>

namespace lookout::hog {
namespace {

TEST(CellGeometryTest, PixelLiesInItsCellAndCellCornerMapsBack) {
  for (int cell : {4, 8, 6}) {
    for (cv::Point origin : {cv::Point(0, 0), cv::Point(3, 5), cv::Point(7, 1)}) {
      for (int y = -20; y < 40; ++y)
        for (int x = -20; x < 40; ++x) {
          const CellIndex c = CellOfPixel({x, y}, cell, origin);
          const cv::Rect r = PixelsOfCell(c, cell, origin);
          ASSERT_TRUE(r.contains({x, y})) << x << "," << y << " cell " << cell;
          ASSERT_EQ(CellOfPixel(r.tl(), cell, origin), c);
          ASSERT_EQ(CellOfPixel(r.br() - cv::Point(1, 1), cell, origin), c);
        }
    }
  }
}

TEST(CellGeometryTest, FloorDivisionBelowTheOrigin) {
  EXPECT_EQ(FloorDiv(-1, 8), -1);
  EXPECT_EQ(FloorDiv(-8, 8), -1);
  EXPECT_EQ(FloorDiv(-9, 8), -2);
  EXPECT_EQ(FloorDiv(7, 8), 0);
  EXPECT_EQ(CellOfPixel({2, 2}, 8, {3, 3}), (CellIndex{-1, -1}));
}

}  // namespace
}  // namespace lookout::hog
