#include "detect/pointing/robot_motion_window.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lookout::pointing {
namespace {

TEST(RobotMotionWindowTest, FirstPoseIsAtRest) {
  RobotMotionWindow w(0.1);
  const RobotMotion m = w.Update(0.0, {1, 2, 0.5});
  EXPECT_EQ(m.velocity, Eigen::Vector2d(0, 0));
  EXPECT_EQ(m.yaw_rate, 0.0);
}

// Driving at 1 m/s along x while turning at 0.5 rad/s, poses every 25 ms: the twist is
// the displacement over the oldest pose that still spans the 0.1 s window.
TEST(RobotMotionWindowTest, TwistIsTheDisplacementOverTheWindow) {
  RobotMotionWindow w(0.1);
  RobotMotion m;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.025 * k;
    m = w.Update(t, {t, 0, 0.5 * t});
  }
  EXPECT_NEAR(m.velocity.x(), 1.0, 1e-9);
  EXPECT_NEAR(m.velocity.y(), 0.0, 1e-12);
  EXPECT_NEAR(m.yaw_rate, 0.5, 1e-9);
}

// A heading that wraps through pi turns by the short way.
TEST(RobotMotionWindowTest, YawRateWrapsThroughPi) {
  RobotMotionWindow w(0.1);
  w.Update(0.0, {0, 0, M_PI - 0.01});
  const RobotMotion m = w.Update(0.1, {0, 0, -M_PI + 0.01});
  EXPECT_NEAR(m.yaw_rate, 0.2, 1e-9);
}

}  // namespace
}  // namespace lookout::pointing
