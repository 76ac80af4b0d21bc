#include "tools/bench/bare_log_odds_grid.h"

#include <algorithm>
#include <cmath>

#include "detect/grid/bresenham.h"

namespace lookout::grid {

BareLogOddsGrid::BareLogOddsGrid(const OccupancyGridOptions& options) : options_(options) {
  // Same geometry and update values as the real grid, so both do the same work.
  const OccupancyGrid reference(options);
  width_ = reference.width_cells();
  height_ = reference.height_cells();
  hit_ = reference.HitDelta();
  miss_ = reference.MissDelta();
  min_ = reference.MinLogOdds();
  max_ = reference.MaxLogOdds();
  cells_.assign(static_cast<size_t>(width_) * height_, 0);
}

int BareLogOddsGrid::QuantizedLogOdds(CellIndex c) const {
  if (c.x < 0 || c.y < 0 || c.x >= width_ || c.y >= height_) return 0;
  return cells_[static_cast<size_t>(c.y) * width_ + c.x];
}

int64_t BareLogOddsGrid::InsertScan(const LaserScan& scan) {
  const double inv = 1.0 / options_.resolution_m;
  const double sx = (scan.laser_pose.x - options_.origin_x_m) * inv;
  const double sy = (scan.laser_pose.y - options_.origin_y_m) * inv;
  const int x0 = static_cast<int>(std::floor(sx)), y0 = static_cast<int>(std::floor(sy));
  if (x0 < 0 || y0 < 0 || x0 >= width_ || y0 >= height_) return 0;
  int64_t updated = 0;
  int16_t* cells = cells_.data();
  const int w = width_, h = height_;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const BeamKind kind = scan.Kind(i);
    const bool hit = kind == BeamKind::kHit;
    const double r = hit ? scan.ranges[i]
                         : kind == BeamKind::kNoReturn ? options_.no_return_clearing_m
                                                       : options_.invalid_clearing_m;
    if (r <= 0.0) continue;
    const double a = scan.laser_pose.theta + scan.Angle(i);
    // Clipped to the grid like OccupancyGrid, so the walk needs no bounds checks.
    const double ddx = r * std::cos(a) * inv, ddy = r * std::sin(a) * inv;
    double t = 1.0;
    if (sx + ddx < 0) t = std::min(t, -sx / ddx);
    if (sx + ddx > w - 1e-6) t = std::min(t, (w - 1e-6 - sx) / ddx);
    if (sy + ddy < 0) t = std::min(t, -sy / ddy);
    if (sy + ddy > h - 1e-6) t = std::min(t, (h - 1e-6 - sy) / ddy);
    const bool end_hit = hit && t >= 1.0;
    const int x1 = std::clamp(static_cast<int>(std::floor(sx + t * ddx)), 0, w - 1);
    const int y1 = std::clamp(static_cast<int>(std::floor(sy + t * ddy)), 0, h - 1);
    TraceLine(x0, y0, x1, y1, [&](int x, int y) {
      int16_t& c = cells[static_cast<size_t>(y) * w + x];
      const int d = (end_hit && x == x1 && y == y1) ? hit_ : miss_;
      c = static_cast<int16_t>(std::clamp(c + d, min_, max_));
      ++updated;
      return true;
    });
  }
  return updated;
}

}  // namespace lookout::grid
