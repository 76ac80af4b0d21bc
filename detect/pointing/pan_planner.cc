#include "detect/pointing/pan_planner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "detect/devices/ptu_motion_model.h"

namespace lookout::pointing {

PointingRule ParsePointingRule(const std::string& name) {
  if (name == "paper") return PointingRule::kPaper;
  if (name == "predictive") return PointingRule::kPredictive;
  throw std::invalid_argument("pointing rule '" + name + "' is not paper or predictive");
}

std::string ToString(PointingRule rule) {
  return rule == PointingRule::kPaper ? "paper" : "predictive";
}

void PanPlannerOptions::Validate() const {
  if (!(deadband_fraction >= 0 && deadband_fraction < 1))
    throw std::invalid_argument("pan planner: deadband_fraction = " +
                                std::to_string(deadband_fraction) + " must be in [0, 1)");
  if (!(latency_s >= 0))
    throw std::invalid_argument("pan planner: latency_s = " + std::to_string(latency_s) +
                                " must be >= 0");
  if (!(frame_margin_fraction >= 0 && frame_margin_fraction < 1))
    throw std::invalid_argument("pan planner: frame_margin_fraction = " +
                                std::to_string(frame_margin_fraction) + " must be in [0, 1)");
  if (!(min_change_rad >= 0))
    throw std::invalid_argument("pan planner: min_change_rad = " +
                                std::to_string(min_change_rad) + " must be >= 0");
}

PanPlanner::PanPlanner(const PanPlannerOptions& options) : options_(options) {
  options_.Validate();
}

namespace {

// Travel time of a rest-to-rest move (the motion model's trapezoid, in radians).
double TravelTime(double distance, const PanUnitDynamics& u) {
  return devices::PtuMotionModel::TravelTime(distance, u.speed_rad_s, u.acceleration_rad_s2,
                                    u.base_speed_rad_s);
}

}  // namespace

Pose2D PredictPose(const Pose2D& robot, const RobotMotion& motion, double dt) {
  const double w = motion.yaw_rate, a0 = robot.theta, a1 = robot.theta + w * dt;
  Eigen::Vector2d d = motion.velocity * dt;
  if (std::abs(w * dt) > 1e-9) {
    // Body-frame velocity (u forward, v left) integrated along the turning heading.
    const double c = std::cos(a0), s = std::sin(a0);
    const double u = c * motion.velocity.x() + s * motion.velocity.y();
    const double v = -s * motion.velocity.x() + c * motion.velocity.y();
    const double si = (std::sin(a1) - std::sin(a0)) / w, ci = (std::cos(a0) - std::cos(a1)) / w;
    d = Eigen::Vector2d(u * si - v * ci, u * ci + v * si);
  }
  return {robot.x + d.x(), robot.y + d.y(), a1};
}

PanDecision PanPlanner::Plan(const CameraGeometry& camera, const Pose2D& robot,
                             const grid::Track& target, double now, double current_pan,
                             double last_command, const PanUnitDynamics& unit,
                             double accel_noise, const PlanContext& context) const {
  PanDecision d;
  const TargetView view = camera.View(robot, target.position, current_pan);
  d.target_in_view = view.in_view;
  double aim = view.alpha;
  bool move = false;
  if (options_.rule == PointingRule::kPaper) {
    // Paper, section 3.3.1: turn only once the target is out of view, to its bearing;
    // out of view at the pan the unit is still turning to counts as out of view.
    move = !view.in_view || !camera.View(robot, target.position, last_command).in_view;
  } else {
    const double half_fov = camera.options().fov_rad / 2;
    const double reach = half_fov * (1 - options_.frame_margin_fraction);
    const auto bearing_at = [&](const grid::Track& tr, double lead) {
      const Pose2D robot_ahead = PredictPose(robot, context.robot_motion, lead);
      const grid::Track ahead = grid::ObjectTracker::Predict(tr, now + lead, accel_noise);
      return camera.View(robot_ahead, ahead.position, current_pan).alpha;
    };
    // The bearing of one track at the unit's arrival, and the lead.
    const auto aim_at = [&](const grid::Track& tr, double* lead) {
      *lead = options_.latency_s;
      double a = 0;
      for (int i = 0; i < 3; ++i) {
        a = bearing_at(tr, *lead);
        *lead = options_.latency_s + TravelTime(camera.PanToward(a) - current_pan, unit);
      }
      return a;
    };
    double lead = options_.latency_s;
    if (context.next && context.may_leave) {
      double lead_target = 0, lead_next = 0;
      const double target_aim = aim_at(target, &lead_target);
      const double next_aim = aim_at(*context.next, &lead_next);
      const double toward = WrapAngle(next_aim - target_aim);
      if (std::abs(toward) > 2 * reach) {
        // Both do not fit: leave the target once the switch comes before the unit, turning
        // toward the next one now, would pass the midpoint between them.
        const double to_next = camera.PanToward(next_aim) - current_pan;
        const double to_mid = camera.PanToward(WrapAngle(target_aim + toward / 2)) - current_pan;
        const double t_mid = to_mid * to_next > 0
            ? devices::PtuMotionModel::TimeToPass(to_next, to_mid, unit.speed_rad_s,
                                         unit.acceleration_rad_s2, unit.base_speed_rad_s)
            : 0.0;
        d.left_for_next = context.leaving || context.next_in_s <= options_.latency_s + t_mid;
      }
      if (d.left_for_next) {
        aim = next_aim;
        lead = lead_next;
      }
    }
    // Fixed point of "where will it be, and where will the robot be, when we get there":
    // two refinements suffice for a walker (the travel time changes little with the small
    // correction). Kept at three also when the robot turns: its yaw rate adds to the
    // bearing's, and for a turn faster than the unit can follow there is no fixed point
    // (the iteration would run away), so the lead stays a bounded, conservative one.
    for (int i = 0; i < 3 && !d.left_for_next; ++i) {
      aim = bearing_at(target, lead);
      if (context.next) {
        // Toward the coming target, keeping the current one `reach` from the axis at most.
        const double toward = WrapAngle(bearing_at(*context.next, lead) - aim);
        aim = WrapAngle(aim + std::clamp(toward, -reach, reach));
      }
      lead = options_.latency_s + TravelTime(camera.PanToward(aim) - current_pan, unit);
    }
    d.lead_time_s = lead;
    const double off = std::abs(WrapAngle(aim - last_command));
    move = !view.in_view || off > options_.deadband_fraction * camera.options().fov_rad / 2;
  }
  d.aim_bearing = aim;
  if (move) {
    const double pan = camera.PanToward(aim);
    // Pan values are within the limits and the unit moves linearly between them.
    if (std::abs(pan - last_command) >= options_.min_change_rad) d.command = pan;
  }
  return d;
}

}  // namespace lookout::pointing
