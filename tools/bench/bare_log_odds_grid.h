// The ceiling for the grid benchmark: the barest Bresenham log-odds loop over a dense
// int16 array covering the same area. No tiles, no once-per-scan rule, no counters, no
// moving cells; every traversed cell gets the miss update and every end cell the hit
// update, clamped. `lookout bench grid` runs it over the same scans as OccupancyGrid so
// the ratio shows what the full pipeline costs over a plain ray walk.
// Thread safety: as OccupancyGrid.
#pragma once

#include <cstdint>
#include <vector>

#include "detect/grid/occupancy_grid.h"

namespace lookout::grid {

class BareLogOddsGrid {
 public:
  // Uses the area, resolution, sensor model, clamps and clearing ranges of `options`.
  explicit BareLogOddsGrid(const OccupancyGridOptions& options);

  // Returns the number of cells updated.
  int64_t InsertScan(const LaserScan& scan);

  // Quantised log-odds in the same units as OccupancyGrid::QuantizedLogOdds.
  int QuantizedLogOdds(CellIndex c) const;
  size_t Bytes() const { return cells_.size() * sizeof(int16_t); }

 private:
  OccupancyGridOptions options_;
  int width_ = 0, height_ = 0;
  int hit_ = 0, miss_ = 0, min_ = 0, max_ = 0;
  std::vector<int16_t> cells_;
};

}  // namespace lookout::grid
