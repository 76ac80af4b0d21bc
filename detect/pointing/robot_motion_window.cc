#include "detect/pointing/robot_motion_window.h"

#include "detect/pointing/camera_geometry.h"

namespace lookout::pointing {

RobotMotion RobotMotionWindow::Update(double t, const Pose2D& robot) {
  poses_.push_back({t, robot});
  while (poses_.size() > 2 && t - poses_[1].first >= window_s_) poses_.pop_front();
  RobotMotion motion;
  if (const double span = t - poses_.front().first; span > 0) {
    const Pose2D& p0 = poses_.front().second;
    motion.velocity = Eigen::Vector2d(robot.x - p0.x, robot.y - p0.y) / span;
    motion.yaw_rate = WrapAngle(robot.theta - p0.theta) / span;
  }
  return motion;
}

}  // namespace lookout::pointing
