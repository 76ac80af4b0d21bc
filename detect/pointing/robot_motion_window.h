// The robot's twist for the runtime's predictions (RuntimeOptions::robot_motion_window_s):
// its displacement over a window of its recent poses, a constant velocity (global frame)
// and yaw rate. One piece of RobotRuntime's loop, on its own so that it can be tested.
//
// Thread safety: none; owned by the runtime's thread.
#pragma once

#include <deque>
#include <utility>

#include "common/pose2d.h"
#include "detect/pointing/pan_planner.h"

namespace lookout::pointing {

class RobotMotionWindow {
 public:
  explicit RobotMotionWindow(double window_s) : window_s_(window_s) {}

  // Adds the pose at time t (non-decreasing) and returns the twist over the oldest pose
  // that still spans the window (the first pose alone: at rest).
  RobotMotion Update(double t, const Pose2D& robot);

 private:
  double window_s_;
  std::deque<std::pair<double, Pose2D>> poses_;
};

}  // namespace lookout::pointing
