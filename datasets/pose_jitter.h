// Moves every scan's poses by a small seeded offset, so that a figure can be measured
// again on a log that differs by less than any laser or odometer could tell: how much the
// figure moves when nothing that matters changes (docs/GRID.md, "How much these figures
// move when nothing changes"). A grid tracker decides cell by cell and track by track, so
// a 0.1 mm change can flip a boundary cell, split a cluster or delay a track's birth, and
// one such event moves a short log's figure by a few hundredths.
//
// Each scan gets its own offset (dx, dy, dtheta), uniform in [-xy_m, xy_m]^2 x
// [-heading_rad, heading_rad], added to both its laser_pose and robot_pose (the mount is
// kept). The offsets come from a 32-bit Mersenne Twister (std::mt19937, whose output the
// C++ standard fixes) mapped by hand to the interval, so a seed gives the same log on
// every platform and standard library. Zero bounds leave the scans untouched.
//
// Thread safety: a pure function of its arguments.
#pragma once

#include <cstdint>
#include <vector>

#include "common/laser_scan.h"

namespace lookout::datasets {

struct PoseJitterOptions {
  // The largest bounds Validate accepts: a jitter, not a new trajectory.
  static constexpr double kMaxXyM = 1.0, kMaxHeadingRad = 0.1;
  double xy_m = 0.0;         // largest offset along x and along y [m]
  double heading_rad = 0.0;  // largest heading offset [rad]
  uint32_t seed = 1;
  // Throws std::invalid_argument naming the field: bounds must be finite, >= 0, and at most
  // kMaxXyM / kMaxHeadingRad.
  void Validate() const;
};

void JitterPoses(std::vector<LaserScan>* scans, const PoseJitterOptions& options);

}  // namespace lookout::datasets
