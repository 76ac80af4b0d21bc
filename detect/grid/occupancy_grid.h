// The global occupancy grid of SPEC §2 with the J-scan counters of SPEC §3.
//
// Represents a bounded rectangle of square cells (default: the paper's 60 m x 80 m at
// 1 cm, centred on the global origin). Storage is allocated in 64 x 64-cell tiles on the
// first update that touches them, from 2 MiB-aligned huge-page chunks (tile_arena.h).
// Each allocated cell takes 2.25 bytes; a uint16 word: int8 log-odds (low byte), quantised
// in steps of kLogOddsStep and updated through two 256-entry tables built from the
// inverse sensor model (p_occ, p_free) and the clamps; uint8 stamp (high byte): the scan
// number (mod 256) of the cell's last update, so that a cell changes once per scan. The
// words are ordered in 4 x 4-cell blocks, so a ray in any direction uses much of each
// 64-byte line it loads. Stamps stay unambiguous because a sweep every kSweepPeriod
// scans re-stamps recently used tiles, and a tile untouched for longer is re-stamped on
// its next touch.
//
// A bitmap in each tile (by rows and by columns, 0.25 byte a cell) marks the cells whose
// log-odds sit at the lower clamp: a free observation leaves them unchanged, so the rays
// skip them without loading their tile line. In a map seen for a while that is most of
// the cells a ray crosses (two free observations reach the clamp with the defaults).
//
// sigma and mu (SPEC §3) count exactly the last J scans (J = history_scans <= 16) and
// are kept without touching the cells the rays cross: mu from a table of the cells hit in
// the last 16 scans (hit_history.h), sigma from the last 16 scans' ray footprints
// (scan_footprint.h), asked only for the cells the detector looks at. FreeCountExceeds
// answers the detector's questions (sigma > N mu, ...) with an early exit.
//
// InsertScan follows SPEC §2: rays from the laser pose by Bresenham on integer cells;
// the end cell of a hit is observed occupied, the cells before it free; no-return beams
// clear up to no_return_clearing_m, invalid beams up to invalid_clearing_m (0: nothing).
// Each cell changes at most once per scan, hits before misses (a cell hit by one beam and
// crossed by another counts as hit). Rays never allocate. The free cells of a scan are
// updated in ray order but through a short queue that prefetches each cell's line some
// dozens of cells ahead; as every free cell gets the same update once, the order does not
// change the result.
//
// Thread safety: const member functions may run concurrently with each other; InsertScan
// needs exclusive access.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "detect/grid/cell_index.h"
#include "detect/grid/hit_history.h"
#include "common/laser_scan.h"
#include "detect/grid/scan_footprint.h"
#include "detect/grid/tile_arena.h"

namespace lookout::grid {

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
  // How the walk went (not part of the grid's state): cells queued for a free update (not
  // at the lower clamp) and tiles at the clamp that rays crossed without testing a cell.
  int64_t cells_queued = 0;
  int64_t tiles_jumped = 0;
};

class OccupancyGrid {
 public:
  static constexpr int kTileBits = 6;
  static constexpr int kTileSize = 1 << kTileBits;
  static constexpr double kLogOddsStep = 0.02;
  static constexpr int kSweepPeriod = 64;

  static constexpr int kTileCells = kTileSize * kTileSize;
  // log-odds | stamp words, then the tile's clamp bitmap by rows and by columns
  static constexpr size_t kTileBytes = kTileCells * 2 + kTileCells / 4;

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
  int QuantizedLogOdds(CellIndex c) const {
    int slot = 0;
    const uint8_t* t = FindTile(c, &slot);
    return t ? static_cast<int8_t>(Hot(t)[slot] & 0xff) : 0;
  }
  double LogOdds(CellIndex c) const { return QuantizedLogOdds(c) * kLogOddsStep; }
  // OG_k(i) = 1 - 1 / (1 + exp(l)); 0.5 for unknown cells.
  double Probability(CellIndex c) const { return ProbabilityFromLogOdds(LogOdds(c)); }
  bool Occupied(CellIndex c) const { return QuantizedLogOdds(c) > 0; }
  // sigma and mu over the last J scans (J = history_scans), as of the latest scan.
  Counters CountersAt(CellIndex c) const {
    return {FreeCount(c), OccupiedCount(c)};
  }
  // mu: the last J scans that hit c.
  int OccupiedCount(CellIndex c) const;
  // sigma: the last J scans that observed c free (crossed it and did not hit it).
  int FreeCount(CellIndex c) const { return CountFree(c, 0, false); }
  // sigma > threshold, deciding as soon as the remaining scans cannot change the answer
  // (the detector's Eq. 3 test sigma > N mu needs only a few footprints for most cells).
  bool FreeCountExceeds(CellIndex c, int threshold) const {
    return threshold < 0 || CountFree(c, threshold, true) > threshold;
  }

  // Distinct cells observed occupied by the latest scan.
  const std::vector<CellIndex>& HitCells() const { return hit_cells_; }
  // Cells observed free by the latest scan that are still OG > 0.5 (only when
  // collect_observed_occupied).
  const std::vector<CellIndex>& ObservedOccupiedCells() const { return observed_occupied_; }

  size_t AllocatedTiles() const { return allocated_tiles_.size(); }
  size_t AllocatedCells() const { return allocated_tiles_.size() * kTileSize * kTileSize; }
  // Bytes of the grid: tiles (2.25 bytes a cell), the tile tables and the counters' hit
  // table and footprints.
  size_t BytesAllocated() const;
  // Address space reserved for tiles (whole 18 MiB chunks; committed only where used).
  size_t BytesReserved() const { return arena_.ReservedBytes(); }

  int HitDelta() const { return hit_delta_; }    // quantised log-odds of p_occ
  int MissDelta() const { return miss_delta_; }  // quantised log-odds of p_free
  int MinLogOdds() const { return min_q_; }
  int MaxLogOdds() const { return max_q_; }

  static double LogOddsFromProbability(double p);
  static double ProbabilityFromLogOdds(double l);

 private:
  // Cell (lx, ly) of a tile -> its slot in both arrays: 4 x 4 blocks, row-major inside
  // a block and across blocks, so slots [16k, 16k + 16) are one block.
  static int Slot(int lx, int ly) {
    return ((ly >> 2) << 8) | ((lx >> 2) << 4) | ((ly & 3) << 2) | (lx & 3);
  }
  static uint16_t* Hot(uint8_t* tile) { return reinterpret_cast<uint16_t*>(tile); }
  static const uint16_t* Hot(const uint8_t* tile) {
    return reinterpret_cast<const uint16_t*>(tile);
  }
  const uint8_t* FindTile(CellIndex c, int* slot) const {
    if (!Contains(c)) return nullptr;
    const uint8_t* t = tile_ptr_[(c.y >> kTileBits) * tiles_x_ + (c.x >> kTileBits)];
    *slot = Slot(c.x & (kTileSize - 1), c.y & (kTileSize - 1));
    return t;
  }
  // sigma; with `early`, counting stops once it exceeds `stop_above` or can no longer.
  int CountFree(CellIndex c, int stop_above, bool early) const;
  uint32_t Key(CellIndex c) const { return static_cast<uint32_t>(c.y) * width_ + c.x; }
  // The tile's clamp bitmap, twice: word ly of RowBits has bit lx set when cell (lx, ly)
  // is at the lower clamp, word lx of ColumnBits bit ly, so that a run of a ray along
  // either axis is tested with one word.
  static uint64_t* RowBits(uint8_t* tile) {
    return reinterpret_cast<uint64_t*>(tile + kTileCells * 2);
  }
  static uint64_t* ColumnBits(uint8_t* tile) { return RowBits(tile) + kTileSize; }
  // Keep the bit of cell (x, y) and its tile's count of cells at the clamp (a cell is at
  // the clamp iff its bit is set: only a free update brings it there, only a hit away).
  void SetSaturated(uint8_t* tile, int x, int y) {
    const int lx = x & (kTileSize - 1), ly = y & (kTileSize - 1);
    RowBits(tile)[ly] |= uint64_t{1} << lx;
    ColumnBits(tile)[lx] |= uint64_t{1} << ly;
    ++saturated_cells_[(y >> kTileBits) * tiles_x_ + (x >> kTileBits)];
  }
  void ClearSaturated(uint8_t* tile, int x, int y) {
    const int lx = x & (kTileSize - 1), ly = y & (kTileSize - 1);
    if (!(RowBits(tile)[ly] >> lx & 1u)) return;
    RowBits(tile)[ly] &= ~(uint64_t{1} << lx);
    ColumnBits(tile)[lx] &= ~(uint64_t{1} << ly);
    --saturated_cells_[(y >> kTileBits) * tiles_x_ + (x >> kTileBits)];
  }

  // The tile's storage, allocated on first touch, its stamps unambiguous.
  uint8_t* TouchTile(int tile_index) {
    uint8_t* t = tile_ptr_[tile_index];
    if (t != nullptr && tile_last_[tile_index] == static_cast<uint32_t>(scan_)) [[likely]]
      return t;
    return TouchTileSlow(tile_index);
  }
  uint8_t* TouchTileSlow(int tile_index);
  // Pass 2 of InsertScan (the free cells of every ray from s); returns the cells visited.
  template <bool kCollect>
  class FreeUpdates;
  template <bool kCollect>
  int64_t WalkFreeCells(CellIndex s, int nb, ScanInsertStats& stats);
  template <bool kAlongX, class Updates>
  void WalkRay(Updates& updates, int n, int major, int minor, int sm, int sn, int gm, int gn,
               int& current_tile, uint8_t*& tile, bool& tile_full);
  void Restamp(uint8_t* tile, uint8_t stale);
  void Sweep();

  OccupancyGridOptions options_;
  int width_ = 0, height_ = 0;
  int tiles_x_ = 0, tiles_y_ = 0;
  TileArena arena_;
  std::vector<uint8_t*> tile_ptr_;    // per tile: its storage, nullptr = unallocated
  std::vector<uint32_t> tile_last_;   // per tile: the last scan that touched it
  std::vector<uint16_t> saturated_cells_;  // per tile: cells at the lower clamp (4096: all)
  std::vector<int> allocated_tiles_;  // the allocated tiles' indices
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
  std::vector<int> visit_;  // per beam: cells its ray observes free
  HitHistory hits_;                          // mu
  std::array<ScanFootprint, 16> footprints_;  // sigma: scan t's footprint at t % 16
  std::array<int64_t, 16> footprint_scan_{};
};

}  // namespace lookout::grid
