// One 2D laser scan as the grid consumes it: ranges on evenly spaced bearings, the time,
// and where the sensor and the robot were. Readers (datasets/laser_log_reader.h) and the
// simulator produce it; the grid (occupancy_grid.h) consumes it.
//
// Conventions: ranges in metres; +infinity (or any value >= max_range) means "no return";
// NaN, 0, negatives and values below min_range mean "invalid reading". Beam i points at
// start_angle + i * angle_increment (radians, counter-clockwise, in the laser frame).
// laser_pose is the sensor's pose in the global (odometry/map) frame and already
// includes the mount offset; robot_pose is the robot base's pose in the same frame.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "common/pose2d.h"

namespace lookout {

enum class BeamKind { kHit, kNoReturn, kInvalid };

struct LaserScan {
  double timestamp = 0.0;        // seconds; may be 0 or meaningless in old logs
  double start_angle = 0.0;      // bearing of beam 0, radians
  double angle_increment = 0.0;  // radians between consecutive beams
  float min_range = 0.0f;        // metres
  float max_range = 0.0f;        // metres; readings at or beyond are "no return"
  std::vector<float> ranges;     // metres, one per beam
  Pose2D laser_pose;             // global frame, mount included
  Pose2D robot_pose;             // global frame

  double Angle(size_t i) const { return start_angle + angle_increment * static_cast<double>(i); }

  // Beam i's return in the laser frame: ranges[i] along Angle(i). Meaningful for a kHit
  // beam. (The grid and the detector's ReturnCell compute the global point from the global
  // bearing instead, clamped ranges included: occupancy_grid.cc.)
  Eigen::Vector2d Point(size_t i) const {
    const double a = Angle(i), r = ranges[i];
    return {r * std::cos(a), r * std::sin(a)};
  }

  BeamKind Kind(size_t i) const {
    const float r = ranges[i];
    if (std::isnan(r) || r <= 0.0f || r < min_range) return BeamKind::kInvalid;
    if (std::isinf(r) || (max_range > 0.0f && r >= max_range)) return BeamKind::kNoReturn;
    return BeamKind::kHit;
  }
};

}  // namespace lookout
