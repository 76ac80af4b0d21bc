#include "detect/grid/occupancy_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "common/invalid_option.h"

namespace lookout::grid {
namespace {

[[noreturn]] void Bad(const char* field, double value, const char* want) {
  ThrowInvalidOption("OccupancyGridOptions", field, value, want);
}

// 2048 tiles of 9 KiB fill exactly nine 2 MiB huge pages.
constexpr size_t kTilesPerChunk = 2048;
static_assert(kTilesPerChunk * OccupancyGrid::kTileBytes % TileArena::kHugePage == 0);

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
  // Cells are keyed by a 32-bit index in the hit table (hit_history.h).
  if (std::ceil(width_m / resolution_m) * std::ceil(height_m / resolution_m) >= 4294967295.0)
    Bad("resolution_m", resolution_m, "gives 2^32 cells or more (at most about 650 km x 650 km at 1 cm)");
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

OccupancyGrid::OccupancyGrid(const OccupancyGridOptions& options)
    : options_(options), arena_(kTileBytes, kTilesPerChunk) {
  options_.Validate();
  width_ = static_cast<int>(std::ceil(options_.width_m / options_.resolution_m - 1e-9));
  height_ = static_cast<int>(std::ceil(options_.height_m / options_.resolution_m - 1e-9));
  tiles_x_ = (width_ + kTileSize - 1) >> kTileBits;
  tiles_y_ = (height_ + kTileSize - 1) >> kTileBits;
  tile_ptr_.assign(static_cast<size_t>(tiles_x_) * tiles_y_, nullptr);
  tile_last_.assign(tile_ptr_.size(), 0);
  saturated_cells_.assign(tile_ptr_.size(), 0);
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
  for (int64_t& t : footprint_scan_) t = -1;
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
  size_t footprints = 0;
  for (const ScanFootprint& f : footprints_) footprints += f.Bytes();
  return arena_.blocks() * kTileBytes + tile_ptr_.size() * sizeof(tile_ptr_[0]) +
         tile_last_.size() * sizeof(tile_last_[0]) +
         saturated_cells_.size() * sizeof(saturated_cells_[0]) +
         allocated_tiles_.capacity() * sizeof(allocated_tiles_[0]) +
         hits_.Bytes() + footprints;
}

void OccupancyGrid::Restamp(uint8_t* tile, uint8_t stale) {
  uint16_t* hot = Hot(tile);
  for (int i = 0; i < kTileCells; ++i)
    hot[i] = static_cast<uint16_t>((hot[i] & 0xffu) | (stale << 8));
}

uint8_t* OccupancyGrid::TouchTileSlow(int tile_index) {
  // Any stamp but the current scan's means "not yet updated by this scan".
  const uint8_t stale = static_cast<uint8_t>(scan_ - 1);
  uint8_t*& t = tile_ptr_[tile_index];
  uint32_t& last = tile_last_[tile_index];
  if (t == nullptr) {
    uint32_t block = 0;
    t = arena_.Allocate(&block);  // zero-filled: log-odds 0
    Restamp(t, stale);
    allocated_tiles_.push_back(tile_index);
  } else if (static_cast<uint32_t>(scan_) - last > kSweepPeriod) {
    // Untouched for more than a sweep period: the sweeps no longer kept its stamps
    // unambiguous, and none of them is the current scan's.
    Restamp(t, stale);
  }
  last = static_cast<uint32_t>(scan_);
  return t;
}

void OccupancyGrid::Sweep() {
  // Runs before the scan's updates: no stamp is the current scan's yet, so all of them
  // can become "the previous scan", which keeps them unambiguous for 255 more scans.
  const uint8_t stale = static_cast<uint8_t>(scan_ - 1);
  for (const int t : allocated_tiles_) {
    if (static_cast<uint32_t>(scan_) - tile_last_[t] > 2 * kSweepPeriod) continue;
    Restamp(tile_ptr_[t], stale);
  }
}

int OccupancyGrid::OccupiedCount(CellIndex c) const {
  if (!Contains(c)) return 0;
  return std::popcount(static_cast<unsigned>(hits_.Bits(Key(c), scan_) & history_mask_));
}

int OccupancyGrid::CountFree(CellIndex c, int stop_above, bool early) const {
  if (!Contains(c)) return 0;
  const unsigned hit = hits_.Bits(Key(c), scan_) & history_mask_;
  // Scans that can still count: the last J (none before the first), less those that hit c.
  const int j = static_cast<int>(std::min<int64_t>(options_.history_scans, scan_));
  int left = j - std::popcount(hit & ((1u << j) - 1u));
  int free = 0;
  for (int a = 0; a < j; ++a) {
    if (early && (free > stop_above || free + left <= stop_above)) break;
    if (hit >> a & 1u) continue;
    --left;
    const int64_t t = scan_ - a;
    const size_t k = static_cast<size_t>(t % 16);
    if (footprint_scan_[k] == t && footprints_[k].ObservedFree(c)) ++free;
  }
  return free;
}

// The free-cell updates of one scan: cells not at the clamp are queued, their tile line
// prefetched, and updated kLookahead cells later, by when the line has usually arrived
// (the cells far from the sensor are in memory, not in cache). Every free cell of a scan
// gets the same update once, so the order does not change the result.
template <bool kCollect>
class OccupancyGrid::FreeUpdates {
 public:
  explicit FreeUpdates(OccupancyGrid& g)
      : g_(g), now_(static_cast<uint8_t>(g.scan_)), min_q_(static_cast<int8_t>(g.min_q_)) {}
  ~FreeUpdates() {
    while (tail_ != head_) Update(queue_[tail_++ % kQueue]);
  }
  // The cells of a tile's row (kAlongX) or column whose bits are set in `todo`:
  // positions tm * 64 + bit along the run's axis, `fixed` across it. Out of line: rare,
  // and it keeps the run loop's registers free.
  int64_t queued = 0, jumps = 0;

  template <bool kAlongX>
  [[gnu::noinline]] void Queue(uint8_t* tile, uint64_t todo, int tm, int fixed) {
    const int lf = fixed & (kTileSize - 1);
    while (todo) {
      const int l = std::countr_zero(todo);
      todo &= todo - 1;
      const int v = tm * kTileSize + l;
      const int lx = kAlongX ? l : lf, ly = kAlongX ? lf : l;
      const int slot = Slot(lx, ly);
      __builtin_prefetch(Hot(tile) + slot, 1);  // for writing: the line is updated
      queue_[head_++ % kQueue] = {tile, slot, kAlongX ? v : fixed, kAlongX ? fixed : v};
      ++queued;
      if (head_ - tail_ > kLookahead) Update(queue_[tail_++ % kQueue]);
    }
  }

 private:
  struct Entry {
    uint8_t* tile;
    int slot;
    int x, y;
  };
  void Update(const Entry& p) {
    uint16_t* hot = Hot(p.tile) + p.slot;
    const uint16_t old = *hot;
    if ((old >> 8) == now_) return;  // already updated by this scan (hit, or another ray)
    const int8_t lo = g_.miss_table_[old & 0xffu];
    *hot = static_cast<uint16_t>(static_cast<uint8_t>(lo) | (now_ << 8));
    if (lo == min_q_) g_.SetSaturated(p.tile, p.x, p.y);
    if constexpr (kCollect)
      if (lo > 0) g_.observed_occupied_.push_back({p.x, p.y});
  }
  // Lookahead measured: 64 beat 24 and 112 (docs/notes/grid_speed.md).
  static constexpr unsigned kQueue = 128, kLookahead = 64;
  static_assert((kQueue & (kQueue - 1)) == 0 && kLookahead < kQueue);
  OccupancyGrid& g_;
  const uint8_t now_;
  const int8_t min_q_;
  Entry queue_[kQueue];
  unsigned head_ = 0, tail_ = 0;
};

template <bool kAlongX, class Updates>
void OccupancyGrid::WalkRay(Updates& updates, int n, int major, int minor, int sm, int sn,
                            int gm, int gn, int& current_tile, uint8_t*& tile, bool& tile_full) {
  // The ray as runs along its major axis (kAlongX: x). After k steps the minor axis has
  // moved m(k) = floor((2 B k + A) / (2 A)) cells (A >= B the major and minor extents;
  // the closed form of TraceLine, scan_footprint.cc), so run m covers the steps
  // K(m) <= k < K(m + 1), K(m) = ceil((2 A m - A) / (2 B)): the first run has K(1) cells,
  // each later one A / B or one more, kept exact without a division per run. A run within
  // one tile is one bitmap word: most runs lie wholly at the clamp and cost that test,
  // whatever their length.
  constexpr size_t kBits = kTileCells * 2 + (kAlongX ? 0 : kTileSize * sizeof(uint64_t));
  int len = n, q = 0, r = 0, d = 1, rem = 0;
  if (minor != 0) {
    d = 2 * minor;
    q = 2 * major / d;
    r = 2 * major % d;
    len = (major + d - 1) / d;
    rem = (major + d - 1) % d;
  }
  const int tiles_x = tiles_x_;
  // When the ray enters a tile, the bitmap line it will need a tile further on is
  // prefetched (the bitmaps of a scan's tiles outgrow the L2 cache): the cell one tile
  // ahead along the major axis, its minor coordinate from the slope.
  const int ahead_minor = major == 0 ? 0 : static_cast<int>(int64_t{kTileSize} * minor / major) * gn;
  const int ahead_major = kTileSize * gm;
  const int extent_major = kAlongX ? width_ : height_, extent_minor = kAlongX ? height_ : width_;
  // Locals (not the references) in the loop: fewer values spilled to the stack.
  int cur = current_tile;
  uint8_t* tp = tile;
  bool full = tile_full;  // every cell of tile `cur` at the clamp (stays so during the walk)
  int left = n, f = sn, p = sm;
  const int back = gm > 0 ? 0 : 1;  // a run's lowest cell: p, or p - len + 1 going down
  bool jumped = false;
  for (;;) {
    len = std::min(len, left);
    const int lo = p - ((len - 1) & -back);
    const int hi = lo + len - 1;
    const int tf = f >> kTileBits, lf = f & (kTileSize - 1);
    // The run's pieces in the tiles it crosses, in travel order (a jump over a tile at the
    // clamp skips what follows it along the ray, never what precedes it).
    int at = back ? hi : lo;
    for (;;) {
      const int tm = at >> kTileBits;
      const int seg_lo = back ? std::max(lo, tm * kTileSize) : at;
      const int seg_hi = back ? at : std::min(hi, tm * kTileSize + kTileSize - 1);
      const int t = kAlongX ? tf * tiles_x + tm : tm * tiles_x + tf;
      if (t != cur) [[unlikely]] {
        cur = t;
        tp = TouchTile(t);
        full = saturated_cells_[t] == kTileCells;
        const int pm = at + ahead_major, pf = f + ahead_minor;
        if (pm >= 0 && pm < extent_major && pf >= 0 && pf < extent_minor) {
          const int t2 = kAlongX ? (pf >> kTileBits) * tiles_x + (pm >> kTileBits)
                                 : (pm >> kTileBits) * tiles_x + (pf >> kTileBits);
          if (const uint8_t* n2 = tile_ptr_[t2])
            __builtin_prefetch(n2 + kBits + (pf & (kTileSize - 1)) * sizeof(uint64_t));
        }
      }
      if (full) {
        // The whole tile is at the clamp: jump to the ray's first step outside it, where
        // the major axis or (at step K(m_out)) the minor axis leaves the tile.
        const int64_t a2 = 2 * int64_t{major}, b2 = 2 * int64_t{minor};
        const int m0 = tm * kTileSize, f0 = tf * kTileSize;
        int64_t k_out = gm > 0 ? m0 + kTileSize - sm : sm - m0 + 1;
        if (minor != 0) {
          const int64_t m_out = gn > 0 ? f0 + kTileSize - sn : sn - f0 + 1;
          k_out = std::min(k_out, (a2 * m_out - major + b2 - 1) / b2);
        }
        jumped = true;
        ++updates.jumps;
        if (k_out >= n) {
          left = 0;  // the ray ends inside the tile
          break;
        }
        const int k = static_cast<int>(k_out);
        const int m = minor == 0 ? 0 : static_cast<int>((b2 * k + major) / a2);
        if (minor != 0) {
          const int64_t next = a2 * (m + 1) - major + b2 - 1;  // N(m + 1): K(m + 1) = N / 2B
          len = static_cast<int>(next / b2) - k;
          rem = static_cast<int>(next % b2);
        } else {
          len = n - k;
        }
        left = n - k;
        p = sm + gm * k;
        f = sn + gn * m;
        break;
      }
      const uint64_t word = reinterpret_cast<const uint64_t*>(tp + kBits)[lf];
      const uint64_t todo =
          (~uint64_t{0} >> (63 - (seg_hi - seg_lo))) << (seg_lo & (kTileSize - 1)) & ~word;
      if (todo) [[unlikely]]
        updates.template Queue<kAlongX>(tp, todo, tm, f);
      if (back ? seg_lo == lo : seg_hi == hi) break;
      at = back ? seg_lo - 1 : seg_hi + 1;
    }
    if (jumped) {
      jumped = false;
      if (left == 0) break;
      continue;
    }
    left -= len;
    if (left == 0) break;
    p += back ? -len : len;
    f += gn;
    rem += r;
    len = q;
    if (rem >= d) {
      rem -= d;
      ++len;
    }
  }
  current_tile = cur;
  tile = tp;
  tile_full = full;
}

template <bool kCollect>
int64_t OccupancyGrid::WalkFreeCells(CellIndex s, int nb, ScanInsertStats& stats) {
  FreeUpdates<kCollect> updates(*this);
  int current_tile = -1;
  uint8_t* tile = nullptr;
  bool tile_full = false;
  int64_t visited = 0;
  for (int i = 0; i < nb; ++i) {
    const int n = visit_[i];  // cells to visit: steps k = 0 .. n-1 of TraceLine(s, end)
    if (n == 0) continue;
    visited += n;
    const int ex = ends_[i][0], ey = ends_[i][1];
    const int a = std::abs(ex - s.x), b = std::abs(ey - s.y);
    const int gx = s.x < ex ? 1 : -1, gy = s.y < ey ? 1 : -1;
    if (a >= b)
      WalkRay<true>(updates, n, a, b, s.x, s.y, gx, gy, current_tile, tile, tile_full);
    else
      WalkRay<false>(updates, n, b, a, s.y, s.x, gy, gx, current_tile, tile, tile_full);
  }
  stats.cells_queued = updates.queued;
  stats.tiles_jumped = updates.jumps;
  return visited;  // the updates still queued are done when `updates` goes
}

ScanInsertStats OccupancyGrid::InsertScan(const LaserScan& scan) {
  ScanInsertStats stats;
  stats.beams = static_cast<int>(scan.ranges.size());
  ++scan_;
  if (scan_ % kSweepPeriod == 0) Sweep();
  if (scan_ % 16 == 0) hits_.Prune(scan_);  // keeps the hit table to 16-32 scans of hits
  hit_cells_.clear();
  observed_occupied_.clear();

  const double inv_res = 1.0 / options_.resolution_m;
  const double sx = (scan.laser_pose.x - options_.origin_x_m) * inv_res;
  const double sy = (scan.laser_pose.y - options_.origin_y_m) * inv_res;
  const CellIndex s{static_cast<int>(std::floor(sx)), static_cast<int>(std::floor(sy))};
  if (!Contains(s) || !std::isfinite(sx) || !std::isfinite(sy) ||
      !std::isfinite(scan.laser_pose.theta)) {
    stats.pose_outside_map = true;  // observes nothing: its footprint slot stays stale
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
    uint8_t* t = TouchTile((e.y >> kTileBits) * tiles_x_ + (e.x >> kTileBits));
    const int slot = Slot(e.x & (kTileSize - 1), e.y & (kTileSize - 1));
    uint16_t& hot = Hot(t)[slot];
    if ((hot >> 8) == now) continue;
    hot = static_cast<uint16_t>(static_cast<uint8_t>(hit_table_[hot & 0xffu]) | (now << 8));
    ClearSaturated(t, e.x, e.y);  // above the clamp now
    hits_.Record(Key(e), scan_);
    hit_cells_.push_back(e);
  }

  // The cells each ray observes free, recorded as this scan's footprint for sigma.
  visit_.resize(nb);
  ScanFootprint& footprint = footprints_[static_cast<size_t>(scan_ % 16)];
  footprint_scan_[static_cast<size_t>(scan_ % 16)] = scan_;
  footprint.Reset(s);
  for (int i = 0; i < nb; ++i) {
    const int ex = ends_[i][0], ey = ends_[i][1];
    int n = std::max(std::abs(ex - s.x), std::abs(ey - s.y)) + (end_is_hit_[i] ? 0 : 1);
    if (!end_is_hit_[i] && ex == s.x && ey == s.y && clear_length_[i] == 0.0f) n = 0;
    visit_[i] = n;
    footprint.AddRay({ex, ey}, n);
  }
  footprint.Finish();

  // Pass 2, misses: every cell before the end (and the whole ray of a no-return or
  // invalid beam) observed free, unless already updated by this scan. The walk covers
  // Bresenham's cells (bresenham.h) run by run (WalkRay) and queues only the cells not at
  // the lower clamp (FreeUpdates); the rays follow each other through the queue, so it
  // never drains between beams.
  if (options_.collect_observed_occupied)
    stats.cells_visited += WalkFreeCells<true>(s, nb, stats);
  else
    stats.cells_visited += WalkFreeCells<false>(s, nb, stats);
  stats.cells_visited += static_cast<int64_t>(stats.hits);
  return stats;
}

}  // namespace lookout::grid
