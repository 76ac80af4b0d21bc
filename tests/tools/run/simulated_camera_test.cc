#include "tools/run/simulated_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "detect/pointing/camera_geometry.h"

namespace lookout::run {
namespace {

std::vector<cv::Mat> Crops() {
  // Two plain 96 x 160 crops (INRIA H96 layout); their content does not matter here.
  return {cv::Mat(160, 96, CV_8UC3, cv::Scalar(20, 40, 200)),
          cv::Mat(160, 96, CV_8UC3, cv::Scalar(200, 40, 20))};
}

// The pan that points the camera (mount at the robot's origin) at `p`.
double PanToward(const Pose2D& robot, const Eigen::Vector2d& p) {
  return pointing::WrapAngle(std::atan2(p.y() - robot.y, p.x() - robot.x) - robot.theta);
}

TEST(SimulatedCameraTest, WithoutCropsFramesShowNoPeople) {
  const auto scenario = datasets::Scenario::Make(datasets::ScenarioKind::kStatic, 1);
  SimulatedCamera camera({}, scenario, {});
  pointing::CameraFrame f;
  ASSERT_TRUE(camera.Grab(5.0, scenario.RobotPoseAt(5.0), 0.0, &f));
  EXPECT_EQ(f.image.cols, 572);
  EXPECT_EQ(f.image.rows, 434);
  EXPECT_EQ(f.image.type(), CV_8UC3);
  EXPECT_FALSE(f.has_people_truth);
  EXPECT_TRUE(f.people.empty());
}

// A walker the camera looks straight at is drawn at the image centre, as tall as the
// pinhole says (f * person_height / depth); turned away, the camera does not show it.
TEST(SimulatedCameraTest, PersonLookedAtIsAtTheCentreWithItsPinholeHeight) {
  const auto scenario = datasets::Scenario::Make(datasets::ScenarioKind::kStatic, 1);
  SimulatedCameraOptions o;
  SimulatedCamera camera(o, scenario, Crops());
  const double t = 5.0;
  const Pose2D robot = scenario.RobotPoseAt(t);
  const auto people = scenario.PeopleAt(t);
  ASSERT_FALSE(people.empty());
  const auto& target = people.front();
  pointing::CameraFrame f;
  ASSERT_TRUE(camera.Grab(t, robot, PanToward(robot, target.position), &f));
  EXPECT_TRUE(f.has_people_truth);
  const pointing::VisiblePerson* seen = nullptr;
  for (const auto& p : f.people)
    if (p.id == target.id) seen = &p;
  ASSERT_NE(seen, nullptr) << "the person looked at is not in the frame";
  const double depth = (target.position - Eigen::Vector2d(robot.x, robot.y)).norm();
  EXPECT_NEAR(seen->box.x + seen->box.width / 2.0, o.width / 2.0, 2.0);
  if (seen->unoccluded) {
    EXPECT_NEAR(seen->box.height, camera.focal_px() * o.person_height_m / depth, 2.0);
  }

  ASSERT_TRUE(camera.Grab(t, robot, pointing::WrapAngle(PanToward(robot, target.position) + M_PI), &f));
  for (const auto& p : f.people) EXPECT_NE(p.id, target.id) << "seen behind the camera";
}

TEST(SimulatedCameraTest, ValidateNamesTheField) {
  SimulatedCameraOptions o;
  o.width = 0;
  try {
    o.Validate();
    FAIL() << "width 0 passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("width"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lookout::run
