#include "datasets/laser_static_map.h"

#include <cmath>
#include <stdexcept>

namespace lookout::datasets {

LaserStaticMap LaserStaticMap::Build(const std::vector<LaserScan>& scans, double bin_m,
                                     double min_fraction) {
  if (!(bin_m > 0)) throw std::invalid_argument("LaserStaticMap: bin_m must be > 0");
  if (!(min_fraction > 0 && min_fraction <= 1))
    throw std::invalid_argument("LaserStaticMap: min_fraction must lie in (0, 1]");
  LaserStaticMap map;
  map.bin_ = bin_m;
  // Per bin: scans that hit it, and the last scan counted (each scan counts once).
  std::unordered_map<int64_t, std::pair<int, int>> hits;
  for (int k = 0; k < static_cast<int>(scans.size()); ++k) {
    const auto& s = scans[k];
    for (size_t i = 0; i < s.ranges.size(); ++i) {
      if (s.Kind(i) != BeamKind::kHit) continue;
      const double a = s.laser_pose.theta + s.Angle(i);
      const double x = s.laser_pose.x + s.ranges[i] * std::cos(a);
      const double y = s.laser_pose.y + s.ranges[i] * std::sin(a);
      auto& h = hits[Key(static_cast<int64_t>(std::floor(x / bin_m)), static_cast<int64_t>(std::floor(y / bin_m)))];
      if (h.second != k + 1) {
        ++h.first;
        h.second = k + 1;
      }
    }
  }
  const double need = min_fraction * static_cast<double>(scans.size());
  for (const auto& [key, h] : hits)
    if (h.first >= need) map.static_[key] = 1;
  return map;
}

bool LaserStaticMap::NearStatic(const Eigen::Vector2d& p, double radius_m) const {
  const int64_t cx = static_cast<int64_t>(std::floor(p.x() / bin_));
  const int64_t cy = static_cast<int64_t>(std::floor(p.y() / bin_));
  const int64_t r = static_cast<int64_t>(std::ceil(radius_m / bin_));
  for (int64_t dy = -r; dy <= r; ++dy)
    for (int64_t dx = -r; dx <= r; ++dx) {
      if (!static_.count(Key(cx + dx, cy + dy))) continue;
      const Eigen::Vector2d c((cx + dx + 0.5) * bin_, (cy + dy + 0.5) * bin_);
      if ((c - p).norm() <= radius_m + bin_ * 0.7072) return true;
    }
  return false;
}

}  // namespace lookout::datasets
