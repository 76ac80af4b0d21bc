#include "detect/grid/occupancy_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>
#include <stdexcept>


namespace lookout::grid {
namespace {

[[noreturn]] void Bad(const char* field, double value, const char* want) {
  std::ostringstream s;
  s << "OccupancyGridOptions." << field << " = " << value << ": " << want;
  throw std::invalid_argument(s.str());
}

// A history as seen `age` scans after its last update (older bits fall off the top).
inline unsigned Aged(uint16_t history, unsigned age) {
  return age >= 16 ? 0u : (static_cast<unsigned>(history) << age) & 0xffffu;
}

int Quantize(double l) { return static_cast<int>(std::lround(l / OccupancyGrid::kLogOddsStep)); }

}  // namespace

void OccupancyGridOptions::Validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    Bad("resolution_m", resolution_m, "must be > 0");
  if (!(width_m > 0.0) || !std::isfinite(width_m)) Bad("width_m", width_m, "must be > 0");
  if (!(height_m > 0.0) || !std::isfinite(height_m)) Bad("height_m", height_m, "must be > 0");
  if (!std::isfinite(origin_x_m)) Bad("origin_x_m", origin_x_m, "must be finite");
  if (!std::isfinite(origin_y_m)) Bad("origin_y_m", origin_y_m, "must be finite");
  if (width_m / resolution_m > 1e6 || height_m / resolution_m > 1e6)
    Bad("resolution_m", resolution_m, "gives more than 1e6 cells along a side");
  if (!(p_occ > 0.5 && p_occ < 1.0)) Bad("p_occ", p_occ, "must lie in (0.5, 1)");
  if (!(p_free > 0.0 && p_free < 0.5)) Bad("p_free", p_free, "must lie in (0, 0.5)");
  // The log-odds are stored in int8 steps of kLogOddsStep: |logit| <= 127 steps.
  const double lim = 1.0 / (1.0 + std::exp(-127 * OccupancyGrid::kLogOddsStep));
  if (!(p_max > 0.5 && p_max <= lim)) Bad("p_max", p_max, "must lie in (0.5, 0.927]");
  if (!(p_min >= 1.0 - lim && p_min < 0.5)) Bad("p_min", p_min, "must lie in [0.073, 0.5)");
  if (p_occ > p_max) Bad("p_occ", p_occ, "must not exceed p_max");
  if (p_free < p_min) Bad("p_free", p_free, "must not be below p_min");
  if (!(no_return_clearing_m >= 0.0) || !std::isfinite(no_return_clearing_m))
    Bad("no_return_clearing_m", no_return_clearing_m, "must be >= 0");
  if (!(invalid_clearing_m >= 0.0) || !std::isfinite(invalid_clearing_m))
    Bad("invalid_clearing_m", invalid_clearing_m, "must be >= 0");
  if (history_scans < 1 || history_scans > 16)
    Bad("history_scans", history_scans, "must lie in [1, 16] (J-bit histories)");
}

double OccupancyGrid::LogOddsFromProbability(double p) { return std::log(p / (1.0 - p)); }
double OccupancyGrid::ProbabilityFromLogOdds(double l) { return 1.0 - 1.0 / (1.0 + std::exp(l)); }

OccupancyGrid::OccupancyGrid(const OccupancyGridOptions& options) : options_(options) {
  options_.Validate();
  width_ = static_cast<int>(std::ceil(options_.width_m / options_.resolution_m - 1e-9));
  height_ = static_cast<int>(std::ceil(options_.height_m / options_.resolution_m - 1e-9));
  tiles_x_ = (width_ + kTileSize - 1) >> kTileBits;
  tiles_y_ = (height_ + kTileSize - 1) >> kTileBits;
  tiles_.resize(static_cast<size_t>(tiles_x_) * tiles_y_);
  // Eq. 2 with l_0 = 0 (prior 0.5): each observation adds the log-odds of the inverse
  // sensor model, then the clamps keep the cell able to change state (SPEC §2).
  hit_delta_ = Quantize(LogOddsFromProbability(options_.p_occ));
  miss_delta_ = Quantize(LogOddsFromProbability(options_.p_free));
  min_q_ = Quantize(LogOddsFromProbability(options_.p_min));
  max_q_ = Quantize(LogOddsFromProbability(options_.p_max));
  for (int i = 0; i < 256; ++i) {
    const int l = static_cast<int8_t>(static_cast<uint8_t>(i));
    hit_table_[i] = static_cast<int8_t>(std::clamp(l + hit_delta_, min_q_, max_q_));
    miss_table_[i] = static_cast<int8_t>(std::clamp(l + miss_delta_, min_q_, max_q_));
  }
  history_mask_ = static_cast<uint16_t>((1u << options_.history_scans) - 1u);
}

CellIndex OccupancyGrid::WorldToCell(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor((p.x() - options_.origin_x_m) / options_.resolution_m)),
          static_cast<int>(std::floor((p.y() - options_.origin_y_m) / options_.resolution_m))};
}

Eigen::Vector2d OccupancyGrid::CellCenter(CellIndex c) const {
  return {options_.origin_x_m + (c.x + 0.5) * options_.resolution_m,
          options_.origin_y_m + (c.y + 0.5) * options_.resolution_m};
}

size_t OccupancyGrid::BytesAllocated() const {
  return allocated_tiles_.size() * sizeof(Tile) + tiles_.size() * sizeof(tiles_[0]) +
         allocated_tiles_.capacity() * sizeof(int);
}

OccupancyGrid::Tile* OccupancyGrid::TouchTile(int tile_index) {
  auto& slot = tiles_[tile_index];
  const uint8_t stale = static_cast<uint8_t>(scan_ - options_.history_scans);
  if (!slot) {
    slot = std::make_unique<Tile>();
    slot->cells.fill(Cell{0, stale, 0, 0});
    slot->last_scan = static_cast<uint32_t>(scan_);
    allocated_tiles_.push_back(tile_index);
    return slot.get();
  }
  Tile* t = slot.get();
  if (t->last_scan != static_cast<uint32_t>(scan_)) {
    // Untouched for more than a sweep period: the sweeps no longer kept its stamps
    // unambiguous, but every history in it is older than J scans, so clear them.
    if (static_cast<uint32_t>(scan_) - t->last_scan > kSweepPeriod)
      for (Cell& c : t->cells) {
        c.stamp = stale;
        c.free_history = 0;
        c.occupied_history = 0;
      }
    t->last_scan = static_cast<uint32_t>(scan_);
  }
  return t;
}

void OccupancyGrid::Sweep() {
  const uint8_t now = static_cast<uint8_t>(scan_);
  const int j = options_.history_scans;
  const uint8_t stale = static_cast<uint8_t>(scan_ - j);
  for (int ti : allocated_tiles_) {
    Tile* t = tiles_[ti].get();
    if (static_cast<uint32_t>(scan_) - t->last_scan > 2 * kSweepPeriod) continue;
    for (Cell& c : t->cells) {
      if (static_cast<uint8_t>(now - c.stamp) >= j) {
        c.stamp = stale;
        c.free_history = 0;
        c.occupied_history = 0;
      }
    }
  }
}

const OccupancyGrid::Cell* OccupancyGrid::FindCell(CellIndex c, const Tile** tile) const {
  if (!Contains(c)) return nullptr;
  const Tile* t = tiles_[(c.y >> kTileBits) * tiles_x_ + (c.x >> kTileBits)].get();
  if (!t) return nullptr;
  if (tile) *tile = t;
  return &t->cells[((c.y & (kTileSize - 1)) << kTileBits) | (c.x & (kTileSize - 1))];
}

int OccupancyGrid::QuantizedLogOdds(CellIndex c) const {
  const Cell* cell = FindCell(c, nullptr);
  return cell ? cell->log_odds : 0;
}

OccupancyGrid::Counters OccupancyGrid::CountersAt(CellIndex c) const {
  const Tile* t = nullptr;
  const Cell* cell = FindCell(c, &t);
  if (!cell || static_cast<uint32_t>(scan_) - t->last_scan > kSweepPeriod) return {};
  const unsigned age = static_cast<uint8_t>(static_cast<uint8_t>(scan_) - cell->stamp);
  const auto shift = [&](uint16_t h) { return std::popcount(Aged(h, age) & history_mask_); };
  return {shift(cell->free_history), shift(cell->occupied_history)};
}

ScanInsertStats OccupancyGrid::InsertScan(const LaserScan& scan) {
  ScanInsertStats stats;
  stats.beams = static_cast<int>(scan.ranges.size());
  ++scan_;
  if (scan_ % kSweepPeriod == 0) Sweep();
  hit_cells_.clear();
  observed_occupied_.clear();

  const double inv_res = 1.0 / options_.resolution_m;
  const double sx = (scan.laser_pose.x - options_.origin_x_m) * inv_res;
  const double sy = (scan.laser_pose.y - options_.origin_y_m) * inv_res;
  const CellIndex s{static_cast<int>(std::floor(sx)), static_cast<int>(std::floor(sy))};
  if (!Contains(s) || !std::isfinite(sx) || !std::isfinite(sy) ||
      !std::isfinite(scan.laser_pose.theta)) {
    stats.pose_outside_map = true;
    return stats;
  }
  const uint8_t now = static_cast<uint8_t>(scan_);
  const int nb = stats.beams;
  ends_.resize(nb);
  end_is_hit_.resize(nb);

  // End cells of all beams first, clipped to the grid (Liang-Barsky on the cell-space
  // segment) so that the ray walks never leave it; a hit beyond the grid becomes a ray
  // that ends at the border without an occupied cell.
  clear_length_.resize(nb);
  const double wmax = width_ - 1e-6, hmax = height_ - 1e-6;
  for (int i = 0; i < nb; ++i) {
    const BeamKind kind = scan.Kind(i);
    double r = 0.0;
    end_is_hit_[i] = 0;
    if (kind == BeamKind::kHit) {
      r = scan.ranges[i];
      end_is_hit_[i] = 1;
      ++stats.hits;
    } else if (kind == BeamKind::kNoReturn) {
      r = options_.no_return_clearing_m;
      ++stats.no_return;
    } else {
      r = options_.invalid_clearing_m;
      ++stats.invalid;
    }
    clear_length_[i] = static_cast<float>(r);
    const double a = scan.laser_pose.theta + scan.Angle(i);
    const double ddx = r * std::cos(a) * inv_res, ddy = r * std::sin(a) * inv_res;
    double t = 1.0;
    if (sx + ddx < 0) t = std::min(t, -sx / ddx);
    if (sx + ddx > wmax) t = std::min(t, (wmax - sx) / ddx);
    if (sy + ddy < 0) t = std::min(t, -sy / ddy);
    if (sy + ddy > hmax) t = std::min(t, (hmax - sy) / ddy);
    if (t < 1.0 && end_is_hit_[i]) {
      end_is_hit_[i] = 0;
      ++stats.endpoints_outside_map;
      clear_length_[i] = 1.0f;  // a ray to the border, not a no-op
    }
    ends_[i] = {std::clamp(static_cast<int>(std::floor(sx + t * ddx)), 0, width_ - 1),
                std::clamp(static_cast<int>(std::floor(sy + t * ddy)), 0, height_ - 1)};
  }

  // Pass 1, hits: each end cell observed occupied once.
  for (int i = 0; i < nb; ++i) {
    if (!end_is_hit_[i]) continue;
    const CellIndex e{ends_[i][0], ends_[i][1]};
    Tile* t = TouchTile((e.y >> kTileBits) * tiles_x_ + (e.x >> kTileBits));
    Cell& c = t->cells[((e.y & (kTileSize - 1)) << kTileBits) | (e.x & (kTileSize - 1))];
    if (c.stamp == now) continue;
    const unsigned age = static_cast<uint8_t>(now - c.stamp);
    c.free_history = static_cast<uint16_t>(Aged(c.free_history, age));
    c.occupied_history = static_cast<uint16_t>(Aged(c.occupied_history, age) | 1u);
    c.log_odds = hit_table_[static_cast<uint8_t>(c.log_odds)];
    c.stamp = now;
    hit_cells_.push_back(e);
  }

  // Pass 2, misses: every cell before the end (and the whole ray of a no-return or
  // invalid beam) observed free, unless already updated by this scan. The walk is
  // Bresenham's (bresenham.h) on tile-local coordinates, so a step is a few integer
  // operations and the tile is looked up only when the ray crosses into another one.
  const bool collect = options_.collect_observed_occupied;
  for (int i = 0; i < nb; ++i) {
    const int ex = ends_[i][0], ey = ends_[i][1];
    const bool hit = end_is_hit_[i];
    const int dx = std::abs(ex - s.x), dy = -std::abs(ey - s.y);
    int n = std::max(dx, -dy) + (hit ? 0 : 1);  // cells to visit
    if (!hit && ex == s.x && ey == s.y && clear_length_[i] == 0.0f) n = 0;
    if (n == 0) continue;
    const int stepx = s.x < ex ? 1 : -1, stepy = s.y < ey ? 1 : -1;
    int err = dx + dy;
    int tx = s.x >> kTileBits, ty = s.y >> kTileBits;
    int lx = s.x & (kTileSize - 1), ly = s.y & (kTileSize - 1);
    Tile* tile = TouchTile(ty * tiles_x_ + tx);
    for (int k = 0;;) {
      Cell& c = tile->cells[(ly << kTileBits) | lx];
      if (c.stamp != now) {
        const unsigned age = static_cast<uint8_t>(now - c.stamp);
        c.free_history = static_cast<uint16_t>(Aged(c.free_history, age) | 1u);
        c.occupied_history = static_cast<uint16_t>(Aged(c.occupied_history, age));
        c.log_odds = miss_table_[static_cast<uint8_t>(c.log_odds)];
        c.stamp = now;
        if (collect && c.log_odds > 0)
          observed_occupied_.push_back({(tx << kTileBits) | lx, (ty << kTileBits) | ly});
      }
      if (++k == n) break;
      const int e2 = 2 * err;
      bool moved_tile = false;
      if (e2 >= dy) {
        err += dy;
        lx += stepx;
        if (static_cast<unsigned>(lx) >= static_cast<unsigned>(kTileSize)) {
          lx &= kTileSize - 1;
          tx += stepx;
          moved_tile = true;
        }
      }
      if (e2 <= dx) {
        err += dx;
        ly += stepy;
        if (static_cast<unsigned>(ly) >= static_cast<unsigned>(kTileSize)) {
          ly &= kTileSize - 1;
          ty += stepy;
          moved_tile = true;
        }
      }
      if (moved_tile) tile = TouchTile(ty * tiles_x_ + tx);
    }
    stats.cells_visited += n;
  }
  stats.cells_visited += static_cast<int64_t>(stats.hits);
  return stats;
}

}  // namespace lookout::grid
