// The exact correspondence between image pixels and HOG cells of a grid whose cell
// (0, 0) starts at pixel `origin`. Cell (cx, cy) covers the pixels
//   origin.x + cx*cell <= x < origin.x + (cx+1)*cell   (same for y).
// CellOfPixel and PixelsOfCell are inverse: every pixel lies in the rectangle of its
// cell, and a cell's rectangle's corner maps back to that cell (tested as a law).
#pragma once

#include <opencv2/core/types.hpp>

namespace lookout::hog {

struct CellIndex {
  int x = 0;
  int y = 0;
  bool operator==(const CellIndex&) const = default;
};

// Floor division: pixels left of or above the origin map to negative cells.
inline int FloorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

inline CellIndex CellOfPixel(cv::Point pixel, int cell_size, cv::Point origin = {0, 0}) {
  return {FloorDiv(pixel.x - origin.x, cell_size), FloorDiv(pixel.y - origin.y, cell_size)};
}

inline cv::Rect PixelsOfCell(CellIndex cell, int cell_size, cv::Point origin = {0, 0}) {
  return {origin.x + cell.x * cell_size, origin.y + cell.y * cell_size, cell_size, cell_size};
}

}  // namespace lookout::hog
