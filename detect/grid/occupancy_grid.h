// The global occupancy grid of SPEC §2 with the J-scan counters of SPEC §3.
//
// Represents a bounded rectangle of square cells (default: the paper's 60 m x 80 m at
// 1 cm, centred on the global origin). Storage is allocated in 64 x 64-cell tiles on the
// first update that touches them. Each allocated cell takes 6 bytes:
//   int8   log-odds, quantised in steps of kLogOddsStep, updated through two 256-entry
//          tables built from the inverse sensor model (p_occ, p_free) and the clamps;
//   uint8  stamp: the scan number (mod 256) of the cell's last update;
//   uint16 free / occupied bit histories: bit a set = observed free / occupied a scans
//          before the last update. sigma and mu (SPEC §3) are the popcounts of the
//          histories shifted by the scans since the last update, masked to J bits, so they
//          count exactly the last J scans (J = history_scans <= 16).
// Stamps stay unambiguous because a sweep every kSweepPeriod scans ages out the histories
// of recently used tiles, and a tile untouched for longer is reset on its next touch
// (its histories are then older than J anyway).
//
// InsertScan follows SPEC §2: rays from the laser pose by Bresenham on integer cells;
// the end cell of a hit is observed occupied, the cells before it free; no-return beams
// clear up to no_return_clearing_m, invalid beams up to invalid_clearing_m (0: nothing).
// Each cell changes at most once per scan, hits before misses (a cell hit by one beam and
// crossed by another counts as hit). Rays never allocate.
//
// Thread safety: const member functions may run concurrently with each other; InsertScan
// needs exclusive access.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "detect/grid/laser_scan.h"

namespace lookout::grid {

struct CellIndex {
  int x = 0;
  int y = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

struct OccupancyGridOptions {
  double origin_x_m = -30.0;  // global coordinates of the grid's lower-left corner
  double origin_y_m = -40.0;
  double width_m = 60.0;  // along global x
  double height_m = 80.0;  // along global y
  double resolution_m = 0.01;
  double p_occ = 0.7;   // inverse sensor model: end cell of a hit
  double p_free = 0.4;  // inverse sensor model: traversed cells
  // Clamps of the log-odds (as probabilities). The default p_min lets one hit turn a
  // cell seen free for a long time into OG > 0.5, so a walker's cells can be "moving".
  double p_min = 0.32;
  double p_max = 0.92;
  double no_return_clearing_m = 30.0;  // free cells along a no-return beam
  double invalid_clearing_m = 0.0;     // free cells along an invalid beam
  int history_scans = 16;              // J of SPEC §3, 1..16 (16: measured, docs/GRID.md)
  // Also collect the cells crossed free by the latest scan that are still OG > 0.5
  // (candidates for the "all occupied" option of the moving-object detector).
  bool collect_observed_occupied = false;

  // Throws std::invalid_argument naming the field and value that are wrong.
  void Validate() const;
};

struct ScanInsertStats {
  int beams = 0;
  int hits = 0;
  int no_return = 0;
  int invalid = 0;
  int endpoints_outside_map = 0;  // hit beams whose end cell lies outside the grid
  bool pose_outside_map = false;  // the scan was skipped: laser outside the grid
  int64_t cells_visited = 0;      // ray steps, including cells already updated
};

class OccupancyGrid {
 public:
  static constexpr int kTileBits = 6;
  static constexpr int kTileSize = 1 << kTileBits;
  static constexpr double kLogOddsStep = 0.02;
  static constexpr int kSweepPeriod = 64;

  struct Cell {
    int8_t log_odds;
    uint8_t stamp;
    uint16_t free_history;
    uint16_t occupied_history;
  };
  static_assert(sizeof(Cell) == 6);

  struct Counters {
    int free = 0;      // sigma
    int occupied = 0;  // mu
  };

  // Validates options (throws std::invalid_argument) and builds the update tables.
  explicit OccupancyGrid(const OccupancyGridOptions& options);

  ScanInsertStats InsertScan(const LaserScan& scan);

  const OccupancyGridOptions& options() const { return options_; }
  int64_t scans() const { return scan_; }
  int width_cells() const { return width_; }
  int height_cells() const { return height_; }

  bool Contains(CellIndex c) const {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_;
  }
  // The cell containing a global point (may lie outside the grid; check Contains).
  CellIndex WorldToCell(const Eigen::Vector2d& p) const;
  Eigen::Vector2d CellCenter(CellIndex c) const;

  // Quantised log-odds (0 = unknown, also for cells outside the grid or unallocated).
  int QuantizedLogOdds(CellIndex c) const;
  double LogOdds(CellIndex c) const { return QuantizedLogOdds(c) * kLogOddsStep; }
  // OG_k(i) = 1 - 1 / (1 + exp(l)); 0.5 for unknown cells.
  double Probability(CellIndex c) const { return ProbabilityFromLogOdds(LogOdds(c)); }
  bool Occupied(CellIndex c) const { return QuantizedLogOdds(c) > 0; }
  // sigma and mu over the last J scans (J = history_scans), as of the latest scan.
  Counters CountersAt(CellIndex c) const;

  // Distinct cells observed occupied by the latest scan.
  const std::vector<CellIndex>& HitCells() const { return hit_cells_; }
  // Cells observed free by the latest scan that are still OG > 0.5 (only when
  // collect_observed_occupied).
  const std::vector<CellIndex>& ObservedOccupiedCells() const { return observed_occupied_; }

  size_t AllocatedTiles() const { return allocated_tiles_.size(); }
  size_t AllocatedCells() const { return allocated_tiles_.size() * kTileSize * kTileSize; }
  // Heap bytes of the grid: tiles plus the tile table.
  size_t BytesAllocated() const;

  int HitDelta() const { return hit_delta_; }    // quantised log-odds of p_occ
  int MissDelta() const { return miss_delta_; }  // quantised log-odds of p_free
  int MinLogOdds() const { return min_q_; }
  int MaxLogOdds() const { return max_q_; }

  static double LogOddsFromProbability(double p);
  static double ProbabilityFromLogOdds(double l);

 private:
  struct Tile {
    uint32_t last_scan = 0;
    std::array<Cell, kTileSize * kTileSize> cells;
  };

  Tile* TouchTile(int tile_index);
  const Cell* FindCell(CellIndex c, const Tile** tile) const;
  void Sweep();

  OccupancyGridOptions options_;
  int width_ = 0, height_ = 0;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<std::unique_ptr<Tile>> tiles_;
  std::vector<int> allocated_tiles_;
  std::array<int8_t, 256> hit_table_{};
  std::array<int8_t, 256> miss_table_{};
  int hit_delta_ = 0, miss_delta_ = 0, min_q_ = 0, max_q_ = 0;
  uint16_t history_mask_ = 0;
  int64_t scan_ = 0;
  std::vector<CellIndex> hit_cells_;
  std::vector<CellIndex> observed_occupied_;
  std::vector<std::array<int, 2>> ends_;  // per-beam ray ends, reused across scans
  std::vector<uint8_t> end_is_hit_;
  std::vector<float> clear_length_;
};

}  // namespace lookout::grid
