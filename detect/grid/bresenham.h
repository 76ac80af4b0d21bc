// Bresenham's line on integer cell coordinates (SPEC §2): the 8-connected cells from
// (x0, y0) to (x1, y1), both ends included, each exactly once, in order from the start.
// Header-only so the grid's ray loop inlines the visitor; allocates nothing.
#pragma once

#include <cstdlib>

namespace lookout::grid {

// Calls visit(x, y) for each cell of the line; stops early when visit returns false.
template <class Visit>
inline void TraceLine(int x0, int y0, int x1, int y1, Visit&& visit) {
  const int dx = std::abs(x1 - x0);
  const int dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1;
  const int sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    if (!visit(x0, y0)) return;
    if (x0 == x1 && y0 == y1) return;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

}  // namespace lookout::grid
