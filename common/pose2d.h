// A planar rigid pose (x, y, theta) and the frame changes of SPEC §1.
//
// Eq. 1 (robot/sensor frame to global): p_g = R(theta) p_l + t.
// Eq. 9 (global to robot/sensor frame) is implemented as the TRUE inverse,
// p_l = R(theta)^T (p_g - t); the matrix printed in the paper is only right for theta = 0.
// Values are plain data; every function is pure and thread-safe.
#pragma once

#include <Eigen/Core>

#include <cmath>

namespace lookout {

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // radians, counter-clockwise from the parent frame's x axis

  // Eq. 1: a point given in this pose's frame, expressed in the parent frame.
  Eigen::Vector2d ToParent(const Eigen::Vector2d& p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y};
  }
  // Eq. 9, true inverse of ToParent: ToLocal(ToParent(p)) == p up to rounding.
  Eigen::Vector2d ToLocal(const Eigen::Vector2d& g) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double dx = g.x() - x, dy = g.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  // The pose `child` (given in this pose's frame) in the parent frame: this ∘ child.
  Pose2D Compose(const Pose2D& child) const {
    const Eigen::Vector2d p = ToParent({child.x, child.y});
    return {p.x(), p.y(), NormalizeAngle(theta + child.theta)};
  }
  Pose2D Inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-(c * x + s * y), -(-s * x + c * y), NormalizeAngle(-theta)};
  }

  // Wraps an angle to (-pi, pi].
  static double NormalizeAngle(double a) {
    a = std::remainder(a, 2.0 * M_PI);
    return a <= -M_PI ? a + 2.0 * M_PI : a;
  }
};

}  // namespace lookout
