#include "detect/pointing/camera_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace lookout::pointing {
namespace {

constexpr double kPi = std::numbers::pi;
double Deg(double d) { return d * kPi / 180; }

TEST(CameraGeometryTest, InverseOfEq1RoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-20, 20), a(-kPi, kPi);
  for (int i = 0; i < 200; ++i) {
    const Pose2D robot{u(rng), u(rng), a(rng)};
    const Eigen::Vector2d p(u(rng), u(rng));
    EXPECT_LT((GlobalToRobot(robot, RobotToGlobal(robot, p)) - p).norm(), 1e-12);
    EXPECT_LT((RobotToGlobal(robot, GlobalToRobot(robot, p)) - p).norm(), 1e-12);
  }
}

TEST(CameraGeometryTest, InverseDiffersFromPaperMatrixWhenRotated) {
  // The paper's printed Eq. 9 translates after rotating: R^T p - t. With the robot at
  // (2, 0) facing +y, a point at (2, 3) is 3 m straight ahead: (3, 0) in the robot frame.
  const Pose2D robot{2, 0, kPi / 2};
  const Eigen::Vector2d p_l = GlobalToRobot(robot, {2, 3});
  EXPECT_NEAR(p_l.x(), 3, 1e-12);
  EXPECT_NEAR(p_l.y(), 0, 1e-12);
}

TEST(CameraGeometryTest, WrapAngleIsHalfOpen) {
  EXPECT_NEAR(WrapAngle(kPi), kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(Deg(190)), Deg(-170), 1e-12);
  EXPECT_NEAR(WrapAngle(Deg(-190)), Deg(170), 1e-12);
  EXPECT_NEAR(WrapAngle(0.25), 0.25, 1e-15);
}

TEST(CameraGeometryTest, TargetAheadIsCentred) {
  const CameraGeometry g(CameraGeometryOptions{});
  const TargetView v = g.View({}, {5, 0}, 0);
  EXPECT_NEAR(v.range, 5, 1e-12);
  EXPECT_NEAR(v.alpha, 0, 1e-12);
  EXPECT_TRUE(v.in_view);
  EXPECT_NEAR(v.column, 572 / 2.0, 1e-9);
}

TEST(CameraGeometryTest, TargetToTheLeftIsLeftOfCentreAndLinearMatchesEq11) {
  CameraGeometryOptions o;
  o.fov_rad = Deg(60);
  const CameraGeometry g(o);
  // 20 deg to the left: Tu = W/2 - (W/FOV) * alpha_cam.
  const Eigen::Vector2d t(4 * std::cos(Deg(20)), 4 * std::sin(Deg(20)));
  const TargetView v = g.View({}, t, 0);
  EXPECT_NEAR(v.alpha, Deg(20), 1e-12);
  EXPECT_TRUE(v.in_view);
  EXPECT_NEAR(v.column, 286 - 572 / Deg(60) * Deg(20), 1e-9);
  EXPECT_LT(v.column, 286);
}

TEST(CameraGeometryTest, TargetToTheSideIsOutOfViewAndPanTurnsToIt) {
  const CameraGeometry g(CameraGeometryOptions{});
  const TargetView v = g.View({}, {0, -3}, 0);  // right side
  EXPECT_NEAR(v.alpha, -kPi / 2, 1e-12);
  EXPECT_FALSE(v.in_view);
  const double pan = g.PanToward(v.alpha);
  EXPECT_NEAR(pan, -kPi / 2, 1e-12);
  const TargetView after = g.View({}, {0, -3}, pan);
  EXPECT_TRUE(after.in_view);
  EXPECT_NEAR(after.column, 286, 1e-9);
}

TEST(CameraGeometryTest, TargetBehindUsesAtan2AndIsClampedToTheLimits) {
  const CameraGeometry g(CameraGeometryOptions{});
  // Slightly left of straight behind: alpha ~ +179 deg (arctan would give ~ -1 deg).
  const TargetView v = g.View({}, {-5, 0.1}, 0);
  EXPECT_NEAR(v.alpha, std::atan2(0.1, -5), 1e-12);
  EXPECT_GT(v.alpha, Deg(178));
  EXPECT_FALSE(v.in_view);
  EXPECT_NEAR(g.PanToward(v.alpha), g.options().pan_max_rad, 1e-12);
  EXPECT_NEAR(g.PanToward(-v.alpha), g.options().pan_min_rad, 1e-12);
}

TEST(CameraGeometryTest, WrapAroundAt180DegreesKeepsTargetInView) {
  CameraGeometryOptions o;
  o.pan_min_rad = -kPi;
  o.pan_max_rad = kPi;
  const CameraGeometry g(o);
  // Camera at +175 deg, target at -175 deg: 10 deg apart, not 350.
  const Eigen::Vector2d t(std::cos(Deg(-175)), std::sin(Deg(-175)));
  const TargetView v = g.View({}, t, Deg(175));
  EXPECT_NEAR(v.alpha_cam, Deg(10), 1e-9);
  EXPECT_TRUE(v.in_view);
  EXPECT_LT(v.column, 286);  // 10 deg counter-clockwise of the optical axis: left
}

TEST(CameraGeometryTest, MountOffsetShiftsAndRotatesTheBearing) {
  CameraGeometryOptions o;
  o.mount = {1.0, 0.5, Deg(90)};  // PTU 1 m ahead, 0.5 m left, zero pan facing left
  const CameraGeometry g(o);
  // Target at (1, 3.5) in the robot frame: 3 m straight along the mount's x axis.
  const TargetView v = g.View({}, {1, 3.5}, 0);
  EXPECT_NEAR(v.range, 3, 1e-12);
  EXPECT_NEAR(v.alpha, 0, 1e-12);
  // Same with a moved, rotated robot: the target moved with it.
  const Pose2D robot{10, -4, Deg(-30)};
  const TargetView w = g.View(robot, RobotToGlobal(robot, {1, 3.5}), 0);
  EXPECT_NEAR(w.range, 3, 1e-9);
  EXPECT_NEAR(w.alpha, 0, 1e-9);
}

TEST(CameraGeometryTest, FovEdgeIsOutOfView) {
  CameraGeometryOptions o;
  o.fov_rad = Deg(60);
  const CameraGeometry g(o);
  EXPECT_TRUE(g.InView(Deg(29.99)));
  EXPECT_FALSE(g.InView(Deg(30)));  // |alpha_cam| >= FOV/2 turns the camera
  EXPECT_FALSE(g.InView(Deg(-30)));
}

TEST(CameraGeometryTest, PinholeAgreesWithLinearAtCentreAndEdgesOnly) {
  CameraGeometryOptions o;
  o.fov_rad = Deg(60);
  const CameraGeometry lin(o);
  o.column_model = ColumnModel::kPinhole;
  const CameraGeometry pin(o);
  for (double a : {0.0, Deg(30), Deg(-30)}) EXPECT_NEAR(lin.Column(a), pin.Column(a), 1e-9);
  // In between, the pinhole column is nearer the centre (tan grows faster than linear
  // only beyond the edge): at 15 deg linear gives 143 px off centre, pinhole 132.9 px.
  EXPECT_NEAR(286 - lin.Column(Deg(15)), 143, 1e-9);
  EXPECT_NEAR(286 - pin.Column(Deg(15)), 286 / std::tan(Deg(30)) * std::tan(Deg(15)), 1e-9);
  EXPECT_GT(std::abs(lin.Column(Deg(15)) - pin.Column(Deg(15))), 5);
}

TEST(CameraGeometryTest, ColumnInverseRoundTrips) {
  for (ColumnModel m : {ColumnModel::kLinear, ColumnModel::kPinhole}) {
    CameraGeometryOptions o;
    o.column_model = m;
    const CameraGeometry g(o);
    for (double a = -0.5; a <= 0.5; a += 0.05)
      EXPECT_NEAR(g.AlphaCamOfColumn(g.Column(a)), a, 1e-12) << ToString(m);
  }
}

TEST(CameraGeometryTest, ValidateNamesTheBadField) {
  CameraGeometryOptions o;
  o.fov_rad = 0;
  try {
    o.Validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fov_rad"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseColumnModel("fisheye"), std::invalid_argument);
  EXPECT_EQ(ParseColumnModel("pinhole"), ColumnModel::kPinhole);
}

}  // namespace
}  // namespace lookout::pointing
