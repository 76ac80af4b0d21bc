// Camera pointing geometry (SPEC §5, paper section 3.3, Eq. 9-12): where a target given in
// the global frame lies relative to the camera on its pan unit, whether it is inside the
// field of view, which pan brings it in, and in which image column it should appear.
//
// Conventions (SPEC §1): frames are right-handed, x forward, y left, angles counter-
// clockwise from x, in radians. The pan angle phi is measured in the PTU mount frame
// (phi = 0 looks along the mount's x axis), counter-clockwise positive. Image columns u
// grow to the right, so a target to the camera's left (alpha_cam > 0) has u < W/2:
//   linear (paper, Eq. 11-12):  Tu = W/2 - (W/FOV) * alpha_cam
//   pinhole:                    u  = W/2 - f * tan(alpha_cam),  f = (W/2) / tan(FOV/2)
// Both agree at the centre and at the edges of the view (alpha_cam = +-FOV/2).
//
// Thread safety: CameraGeometry is immutable after construction; all methods are const
// and may be called from any thread.
#pragma once

#include <Eigen/Core>

#include <string>

#include "common/pose2d.h"

namespace lookout::pointing {

// Poses (the robot in the global frame, a sensor mount in the robot frame) are the one
// lookout::Pose2D of common/pose2d.h.

// Wraps an angle into (-pi, pi].
double WrapAngle(double a);

// Eq. 1: p_g = R(theta) p_l + t.
Eigen::Vector2d RobotToGlobal(const Pose2D& robot, const Eigen::Vector2d& p_l);
// Eq. 9 read as the true inverse of Eq. 1 (SPEC §1): p_l = R(theta)^T (p_g - t).
Eigen::Vector2d GlobalToRobot(const Pose2D& robot, const Eigen::Vector2d& p_g);

enum class ColumnModel { kLinear, kPinhole };
// "linear" / "pinhole"; Parse throws std::invalid_argument naming the bad value.
ColumnModel ParseColumnModel(const std::string& name);
std::string ToString(ColumnModel model);

struct CameraGeometryOptions {
  int image_width = 572;            // W, pixels (the paper's images are 572 x 434)
  double fov_rad = 1.0471975511966;  // horizontal field of view (60 deg)
  ColumnModel column_model = ColumnModel::kLinear;
  Pose2D mount;                     // PTU mount in the robot frame (paper: the origin)
  double pan_min_rad = -2.77357;    // unit limits (PTU-D46: -3090 steps of 185.1428")
  double pan_max_rad = 2.77357;

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

// Everything SPEC §5 derives for one target at one pan position.
struct TargetView {
  double range = 0;      // Eq. 10, r = hypot(tx, ty) in the mount frame
  double alpha = 0;      // Eq. 10, atan2(ty, tx) in the mount frame, (-pi, pi]
  double alpha_cam = 0;  // alpha - phi wrapped to (-pi, pi]
  bool in_view = false;  // |alpha_cam| < FOV/2
  double column = 0;     // predicted image column (Eq. 11-12 or pinhole); valid if in_view
};

class CameraGeometry {
 public:
  // Requires options.Validate() to pass (it is called here and throws otherwise).
  explicit CameraGeometry(const CameraGeometryOptions& options);

  const CameraGeometryOptions& options() const { return options_; }
  double focal_px() const { return focal_px_; }

  // Target (global frame) seen from the camera with the robot at `robot` and pan `pan`.
  TargetView View(const Pose2D& robot, const Eigen::Vector2d& target_g, double pan) const;
  // Target position in the PTU mount frame (Eq. 9 then the mount offset).
  Eigen::Vector2d ToMount(const Pose2D& robot, const Eigen::Vector2d& target_g) const;

  // The pan that looks at bearing alpha (mount frame), within the unit's limits.
  double PanToward(double alpha) const;
  // True when |alpha_cam| < FOV/2 (the paper turns the camera when it is >= FOV/2).
  bool InView(double alpha_cam) const;
  // Image column of a ray at alpha_cam (radians, |alpha_cam| < pi/2 for pinhole).
  double Column(double alpha_cam) const;
  // Inverse of Column: the alpha_cam whose column is u.
  double AlphaCamOfColumn(double u) const;

 private:
  CameraGeometryOptions options_;
  double focal_px_;
};

}  // namespace lookout::pointing
