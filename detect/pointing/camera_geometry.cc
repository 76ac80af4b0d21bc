#include "detect/pointing/camera_geometry.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace lookout::pointing {
namespace {

Eigen::Matrix2d Rotation(double theta) {
  return Eigen::Rotation2Dd(theta).toRotationMatrix();
}

[[noreturn]] void Bad(const std::string& field, double value, const std::string& why) {
  std::ostringstream s;
  s << "camera geometry: " << field << " = " << value << " " << why;
  throw std::invalid_argument(s.str());
}

}  // namespace

double WrapAngle(double a) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  a = std::fmod(a, kTwoPi);              // (-2pi, 2pi)
  if (a <= -std::numbers::pi) a += kTwoPi;
  if (a > std::numbers::pi) a -= kTwoPi;
  return a;
}

Eigen::Vector2d RobotToGlobal(const Pose2D& robot, const Eigen::Vector2d& p_l) {
  return Rotation(robot.theta) * p_l + Eigen::Vector2d(robot.x, robot.y);
}

Eigen::Vector2d GlobalToRobot(const Pose2D& robot, const Eigen::Vector2d& p_g) {
  // SPEC §1: the matrix printed as Eq. 9 rotates after translating only correctly for
  // theta = 0; the inverse of a rigid motion is R^T (p - t).
  return Rotation(robot.theta).transpose() * (p_g - Eigen::Vector2d(robot.x, robot.y));
}

ColumnModel ParseColumnModel(const std::string& name) {
  if (name == "linear") return ColumnModel::kLinear;
  if (name == "pinhole") return ColumnModel::kPinhole;
  throw std::invalid_argument("column model '" + name + "' is not linear or pinhole");
}

std::string ToString(ColumnModel model) {
  return model == ColumnModel::kLinear ? "linear" : "pinhole";
}

void CameraGeometryOptions::Validate() const {
  if (image_width < 1) Bad("image_width", image_width, "must be >= 1");
  if (!(fov_rad > 0 && fov_rad < std::numbers::pi))
    Bad("fov_rad", fov_rad, "must be in (0, pi) (a pinhole camera sees less than 180 deg)");
  if (!std::isfinite(mount.x) || !std::isfinite(mount.y) || !std::isfinite(mount.theta))
    Bad("mount", mount.x, "must be finite");
  if (!(pan_min_rad <= 0 && pan_min_rad >= -std::numbers::pi))
    Bad("pan_min_rad", pan_min_rad, "must be in [-pi, 0]");
  if (!(pan_max_rad >= 0 && pan_max_rad <= std::numbers::pi))
    Bad("pan_max_rad", pan_max_rad, "must be in [0, pi]");
}

CameraGeometry::CameraGeometry(const CameraGeometryOptions& options) : options_(options) {
  options_.Validate();
  focal_px_ = (options_.image_width / 2.0) / std::tan(options_.fov_rad / 2);
}

Eigen::Vector2d CameraGeometry::ToMount(const Pose2D& robot,
                                        const Eigen::Vector2d& target_g) const {
  // Global -> robot (Eq. 9), then robot -> mount by the same inverse with the mount pose.
  const Eigen::Vector2d p_l = GlobalToRobot(robot, target_g);
  return GlobalToRobot(options_.mount, p_l);
}

TargetView CameraGeometry::View(const Pose2D& robot, const Eigen::Vector2d& target_g,
                                double pan) const {
  const Eigen::Vector2d p = ToMount(robot, target_g);
  TargetView v;
  v.range = std::hypot(p.x(), p.y());       // Eq. 10
  v.alpha = std::atan2(p.y(), p.x());        // atan2, so that targets behind work (SPEC §5)
  v.alpha_cam = WrapAngle(v.alpha - pan);
  v.in_view = InView(v.alpha_cam);
  v.column = v.in_view ? Column(v.alpha_cam) : 0.0;
  return v;
}

double CameraGeometry::PanToward(double alpha) const {
  const double a = WrapAngle(alpha);
  return std::clamp(a, options_.pan_min_rad, options_.pan_max_rad);
}

bool CameraGeometry::InView(double alpha_cam) const {
  return std::abs(alpha_cam) < options_.fov_rad / 2;
}

double CameraGeometry::Column(double alpha_cam) const {
  const double half_w = options_.image_width / 2.0;
  if (options_.column_model == ColumnModel::kLinear)
    return half_w - (options_.image_width / options_.fov_rad) * alpha_cam;  // Eq. 11-12
  return half_w - focal_px_ * std::tan(alpha_cam);
}

double CameraGeometry::AlphaCamOfColumn(double u) const {
  const double half_w = options_.image_width / 2.0;
  if (options_.column_model == ColumnModel::kLinear)
    return (half_w - u) * options_.fov_rad / options_.image_width;
  return std::atan((half_w - u) / focal_px_);
}

}  // namespace lookout::pointing
