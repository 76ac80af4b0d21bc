// Simulated worlds for the laser tracker (SPEC §6's two experiments plus a crowded one).
//
// A Scenario is a static 2D world (hangar walls, an aircraft outline seen from above,
// boxes: closed polygons in the global frame, metres), pedestrians walking closed
// waypoint loops at constant speed (0.5-2 m/s), and a robot that stands still or drives
// its own waypoint loop. Everything is a deterministic function of (kind, seed) and of
// time, so other components (a simulated camera, the robot runtime) can query the same
// world: World(), PeopleAt(t), RobotPoseAt(t).
//
// Scenarios:
//   static  - robot parked at the origin facing +x; two pedestrians walk so that their
//             order of distance to the robot swaps back and forth (paper, experiment 1);
//   moving  - the robot drives straight ahead at 0.3 m/s while two pedestrians zigzag
//             ahead of it so that their order of distance swaps, as in experiment 1
//             (paper, experiment 2: "similar to the first except that the robot and the
//             pedestrians are moving");
//   crowded - robot parked; twelve pedestrians on seeded random loops in front of it;
//   loop    - beyond the paper: the robot drives a 10 m x 8 m loop at 0.6 m/s among three
//             pedestrians who walk into and out of the laser's blind sector behind it as it
//             turns, rounding each corner on an arc at a yaw rate of kRobotYawRateRadS (a
//             robot cannot turn 90 degrees between two scans). The hardest of the four for
//             the pointing rules (docs/POINTING.md).
// Values are immutable after Make; all member functions are const and thread-safe.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "common/pose2d.h"

namespace lookout::datasets {

enum class ScenarioKind { kStatic, kMoving, kCrowded, kLoop };

// "static" | "moving" | "crowded" | "loop"; throws std::invalid_argument naming the bad value.
ScenarioKind ParseScenarioKind(const std::string& name);
std::string ScenarioName(ScenarioKind kind);

struct WorldPolygon {
  std::string name;                       // "wall", "aircraft", "box"
  std::vector<Eigen::Vector2d> vertices;  // closed: last joins first
};

// A pedestrian as a laser at leg height sees it: two leg discs either side of the body
// centre, across the walking direction (no gait: both legs move with the body).
struct PersonState {
  int id = 0;
  Eigen::Vector2d position{0, 0};  // global frame, centre of the body (midway between legs)
  Eigen::Vector2d velocity{0, 0};  // m/s
  double leg_radius = 0.06;
  Eigen::Vector2d legs[2] = {{0, 0}, {0, 0}};  // leg centres, global frame
};

// A closed loop through waypoints, walked at constant speed.
//
// turn_radius_m = 0 (walkers): straight legs, sharp corners (the direction of travel jumps
// at a waypoint); the loop starts at the first waypoint.
// turn_radius_m > 0 (the robot): each corner is rounded by a circular arc of that radius
// tangent to both legs (shrunk where a leg is too short to hold both tangents: the
// tangent length is at most half of each adjacent leg; a reversal, turn >= 179.9 deg,
// stays sharp), so the direction of travel turns at speed / radius rad/s at most and
// the path passes within radius * (1 / cos(turn / 2) - 1) of each waypoint (0.41 radius
// at 90 degrees). The loop starts where the arc of the first waypoint ends, heading
// along the first leg.
struct WaypointLoop {
  std::vector<Eigen::Vector2d> waypoints;
  double speed_mps = 1.0;
  double turn_radius_m = 0.0;

  // Position and velocity at time t >= 0 (a single waypoint: standing still). The
  // velocity is the direction of travel times the speed, continuous along the arcs.
  void At(double t, Eigen::Vector2d* position, Eigen::Vector2d* velocity) const;
};

// The simulated robot's yaw rate on its corners, rad/s (moving and loop scenarios), see scenario.cc.
inline constexpr double kRobotYawRateRadS = 0.7853981633974483;  // 45 deg/s

class Scenario {
 public:
  static Scenario Make(ScenarioKind kind, uint64_t seed);

  ScenarioKind kind() const { return kind_; }
  double duration_s() const { return duration_s_; }
  const std::vector<WorldPolygon>& World() const { return world_; }
  std::vector<PersonState> PeopleAt(double t) const;
  // The robot base's true pose; heading along its path (fixed when parked), i.e. the
  // direction of its velocity, which turns at most kRobotYawRateRadS on the corners.
  Pose2D RobotPoseAt(double t) const;
  // The laser's pose in the robot frame (mount offset).
  const Pose2D& laser_mount() const { return laser_mount_; }
  const std::vector<WaypointLoop>& walkers() const { return walkers_; }
  const WaypointLoop& robot_path() const { return robot_path_; }

 private:
  ScenarioKind kind_ = ScenarioKind::kStatic;
  double duration_s_ = 30.0;
  std::vector<WorldPolygon> world_;
  std::vector<WaypointLoop> walkers_;
  std::vector<double> radii_;
  WaypointLoop robot_path_;
  double parked_heading_ = 0.0;
  Pose2D laser_mount_{0.2, 0.0, 0.0};
};

}  // namespace lookout::datasets
