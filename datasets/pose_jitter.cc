#include "datasets/pose_jitter.h"

#include <cmath>
#include <random>

#include "common/invalid_option.h"

namespace lookout::datasets {

void PoseJitterOptions::Validate() const {
  if (!(std::isfinite(xy_m) && xy_m >= 0 && xy_m <= kMaxXyM))
    ThrowInvalidOption("PoseJitterOptions", "xy_m", xy_m, "must lie in [0, 1] m");
  if (!(std::isfinite(heading_rad) && heading_rad >= 0 && heading_rad <= kMaxHeadingRad))
    ThrowInvalidOption("PoseJitterOptions", "heading_rad", heading_rad, "must lie in [0, 0.1] rad");
}

void JitterPoses(std::vector<LaserScan>* scans, const PoseJitterOptions& o) {
  o.Validate();
  if (o.xy_m == 0 && o.heading_rad == 0) return;
  std::mt19937 rng(o.seed);
  // [-1, 1] from one 32-bit draw, the same on every standard library.
  const auto unit = [&rng] { return static_cast<double>(rng()) / 4294967295.0 * 2.0 - 1.0; };
  for (LaserScan& s : *scans) {
    const double dx = o.xy_m * unit(), dy = o.xy_m * unit(), dt = o.heading_rad * unit();
    for (Pose2D* p : {&s.laser_pose, &s.robot_pose}) {
      p->x += dx;
      p->y += dy;
      p->theta += dt;
    }
  }
}

}  // namespace lookout::datasets
