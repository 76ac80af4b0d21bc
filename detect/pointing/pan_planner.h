// When and where to turn the camera (SPEC §5). Two rules, selectable:
//  - paper: move only when the target has left the field of view (|alpha_cam| >= FOV/2),
//    then aim at its current bearing (paper section 3.3.1). "The field of view" is the
//    camera's now and where the unit is still turning to (the last command): a unit
//    completing an earlier move would otherwise carry an in-view target out of the image
//    with no command to stop it;
//  - predictive: aim at the bearing the target's track will have when the unit arrives
//    there (Kalman prediction, ObjectTracker::Predict, over the unit's travel time from
//    its motion model plus the command latency), re-aiming whenever that predicted
//    bearing is more than `deadband_fraction` of FOV/2 off the camera's axis. Beyond the
//    paper's rule it also predicts the robot (its own turn moves every bearing: 45 deg/s
//    on the simulated robot's corners) and anticipates a switch of target: when the
//    runtime names the track predicted to be the nearest shortly (PlanContext::next), the
//    aim moves toward it as far as keeps the current target inside the view with
//    `frame_margin_fraction` of FOV/2 to spare, so that both are in view when they fit
//    and the slew after the switch is shorter when they do not. When they do not fit and
//    the switch is a firm one (PlanContext::may_leave), the unit leaves the
//    target for it once the switch is nearer than the time the unit needs to reach the
//    midpoint between them: between the target leaving the image and the next one
//    entering it, neither is in view whatever the timing, and that dark interval then
//    contains the switch, so it costs no more than the slew itself (turning only after
//    the switch adds the time before it; turning early, the time after it).
//
// Thread safety: immutable after construction; Plan is const.
#pragma once

#include <optional>
#include <string>

#include "detect/grid/object_tracker.h"
#include "detect/pointing/camera_geometry.h"

namespace lookout::pointing {

enum class PointingRule { kPaper, kPredictive };
// "paper" / "predictive"; Parse throws std::invalid_argument naming the bad value.
PointingRule ParsePointingRule(const std::string& name);
std::string ToString(PointingRule rule);

struct PanPlannerOptions {
  PointingRule rule = PointingRule::kPaper;
  double deadband_fraction = 0.3;  // predictive: re-aim beyond this part of FOV/2
  double latency_s = 0.03;         // predictive: command latency added to the travel time
  double min_change_rad = 0.002;   // smaller changes of the command are not sent
  // predictive, anticipating a switch: the current target stays this part of FOV/2 inside
  // the view's edge (a person is ~4 deg wide at 7 m; 0.25 of 30 deg = 7.5 deg).
  double frame_margin_fraction = 0.25;

  void Validate() const;  // throws std::invalid_argument naming the field
};

struct PanUnitDynamics {
  double speed_rad_s = 1.6;
  double acceleration_rad_s2 = 3.6;
  double base_speed_rad_s = 0;  // speeds up to this change at once (PtuMotionModel)
};

// The robot's motion (from its recent poses), for predicting its pose: a constant twist.
struct RobotMotion {
  Eigen::Vector2d velocity{0, 0};  // global frame, m/s
  double yaw_rate = 0;             // rad/s
};
// The pose after `dt` seconds at a constant twist (the body-frame velocity turns with the
// robot: an arc).
Pose2D PredictPose(const Pose2D& robot, const RobotMotion& motion, double dt);

// What the predictive rule may use beyond the target (all optional).
struct PlanContext {
  RobotMotion robot_motion;
  const grid::Track* next = nullptr;  // predicted to be the nearest soon (not the target)
  double next_in_s = 0;               // ...this far ahead (0: it is the nearest now)
  // The target may be left for the next one when both do not fit in the view (see
  // PanPlanner): the runtime sets it for a switch it predicts firmly (a walker, at the
  // laser view's edge: the target walking out of it or a remembered walker coming back).
  bool may_leave = false;
  // The unit already left the target for this same next one (the previous cycle's
  // PanDecision::left_for_next): it keeps going, a slew is not undone halfway.
  bool leaving = false;
};

struct PanDecision {
  std::optional<double> command;  // new pan to send, rad; empty: leave the unit alone
  double aim_bearing = 0;         // the bearing aimed at (mount frame), rad
  double lead_time_s = 0;         // predictive: how far ahead the track was predicted
  bool left_for_next = false;     // predictive: aimed at PlanContext::next, not the target
  bool target_in_view = false;    // at the current pan, from the current track state
};

class PanPlanner {
 public:
  explicit PanPlanner(const PanPlannerOptions& options);

  // `target` is the chosen track, its state at `now`; `current_pan` the unit's reported
  // (or last known) pan; `last_command` the pan last sent (for the deadband and the
  // min_change test).
  PanDecision Plan(const CameraGeometry& camera, const Pose2D& robot, const grid::Track& target,
                   double now, double current_pan, double last_command,
                   const PanUnitDynamics& unit, double accel_noise,
                   const PlanContext& context = {}) const;

  const PanPlannerOptions& options() const { return options_; }

 private:
  PanPlannerOptions options_;
};

}  // namespace lookout::pointing
