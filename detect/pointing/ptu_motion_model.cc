#include "detect/pointing/ptu_motion_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lookout::pointing {

void PtuAxisOptions::Validate() const {
  auto bad = [](const char* field, double v, const char* why) {
    std::ostringstream s;
    s << "PTU axis: " << field << " = " << v << " " << why;
    throw std::invalid_argument(s.str());
  };
  if (!(min_steps <= 0)) bad("min_steps", min_steps, "must be <= 0");
  if (!(max_steps >= 0)) bad("max_steps", max_steps, "must be >= 0");
  if (!(speed > 0)) bad("speed", speed, "must be > 0");
  if (!(acceleration > 0)) bad("acceleration", acceleration, "must be > 0");
}

PtuMotionModel::PtuMotionModel(const PtuAxisOptions& options) : options_(options) {
  options_.Validate();
}

void PtuMotionModel::SetTarget(double steps) {
  target_ = std::clamp(steps, options_.min_steps, options_.max_steps);
}

void PtuMotionModel::SetSpeed(double v) { options_.speed = std::max(v, 1.0); }
void PtuMotionModel::SetAcceleration(double a) { options_.acceleration = std::max(a, 1.0); }

void PtuMotionModel::Halt() {
  // Target the stopping point: v^2 / 2a ahead in the direction of motion.
  const double stop = velocity_ * std::abs(velocity_) / (2 * options_.acceleration);
  target_ = std::clamp(position_ + stop, options_.min_steps, options_.max_steps);
}

void PtuMotionModel::Advance(double dt) {
  // Integrate in 1 ms sub-steps: accelerate towards the target up to the speed limit and
  // brake when the stopping distance reaches the distance left (bang-bang control).
  const double a = options_.acceleration;
  const double vmax = options_.speed;
  double left = dt;
  while (left > 0) {
    const double h = std::min(left, 1e-3);
    left -= h;
    const double d = target_ - position_;
    if (std::abs(d) < 0.5 && std::abs(velocity_) <= a * h) {
      position_ = target_;
      velocity_ = 0;
      continue;
    }
    const double dir = d > 0 ? 1.0 : -1.0;
    // Stopping distance if braking began after this sub-step.
    const double stopping = velocity_ * velocity_ / (2 * a) + std::abs(velocity_) * h;
    double v_new;
    if (velocity_ * dir < 0 || stopping < std::abs(d)) {
      v_new = velocity_ + dir * a * h;                       // speed up (or turn round)
      v_new = std::clamp(v_new, -vmax, vmax);
    } else {
      v_new = velocity_ - dir * a * h;                       // brake
      if (v_new * dir < 0) v_new = 0;
    }
    // Don't overshoot the target within one sub-step.
    double step = 0.5 * (velocity_ + v_new) * h;
    if ((d > 0 && step > d) || (d < 0 && step < d)) {
      step = d;
      v_new = 0;
    }
    position_ = std::clamp(position_ + step, options_.min_steps, options_.max_steps);
    velocity_ = v_new;
  }
}

double PtuMotionModel::TravelTime(double distance, double speed, double acceleration) {
  const double d = std::abs(distance);
  if (d == 0) return 0;
  if (d >= speed * speed / acceleration) return d / speed + speed / acceleration;
  return 2 * std::sqrt(d / acceleration);
}

}  // namespace lookout::pointing
