// Where a log's static structure is: coarse bins hit in at least min_fraction of the
// scans (meant for logs from a parked sensor). Used to count false moving objects on
// static structure in real logs without labels for it. Immutable after Build; thread-safe.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "common/laser_scan.h"

namespace lookout::datasets {

class LaserStaticMap {
 public:
  // Requires bin_m > 0 and 0 < min_fraction <= 1 (throws std::invalid_argument).
  static LaserStaticMap Build(const std::vector<LaserScan>& scans, double bin_m = 0.05,
                              double min_fraction = 0.5);

  // True when a static bin lies within radius_m of p (global frame).
  bool NearStatic(const Eigen::Vector2d& p, double radius_m) const;
  size_t StaticBins() const { return static_.size(); }

 private:
  static int64_t Key(int64_t x, int64_t y) { return (x << 32) ^ (y & 0xffffffffLL); }
  double bin_ = 0.05;
  std::unordered_map<int64_t, char> static_;
};

}  // namespace lookout::datasets
