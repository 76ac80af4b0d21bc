// A cell of the occupancy grid: integer column x and row y (cell (0, 0) is the grid's
// lower-left corner). Plain value type.
#pragma once

namespace lookout::grid {

struct CellIndex {
  int x = 0;
  int y = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

}  // namespace lookout::grid
