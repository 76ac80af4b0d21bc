#include "datasets/pose_jitter.h"

#include <cmath>
#include <random>
#include <string>

#include "common/invalid_option.h"
#include "common/shortest_number.h"

namespace lookout::datasets {

void PoseJitterOptions::Validate() const {
  // The bound in the message comes from the same constant as the check.
  const auto check = [](const char* field, double v, double max, const char* unit) {
    if (!(std::isfinite(v) && v >= 0 && v <= max)) {
      const std::string want = "must lie in [0, " + ShortestText(max) + "] " + unit;
      ThrowInvalidOption("PoseJitterOptions", field, v, want.c_str());
    }
  };
  check("xy_m", xy_m, kMaxXyM, "m");
  check("heading_rad", heading_rad, kMaxHeadingRad, "rad");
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
