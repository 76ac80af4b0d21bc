#include "detect/devices/ptu_motion_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lookout::devices {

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
  if (!(base_speed >= 0)) bad("base_speed", base_speed, "must be >= 0");
}

PtuMotionModel::PtuMotionModel(const PtuAxisOptions& options) : options_(options) {
  options_.Validate();
}

void PtuMotionModel::SetTarget(double steps) {
  target_ = std::clamp(steps, options_.min_steps, options_.max_steps);
}

void PtuMotionModel::SetSpeed(double v) { options_.speed = std::max(v, 1.0); }
void PtuMotionModel::SetAcceleration(double a) { options_.acceleration = std::max(a, 1.0); }
void PtuMotionModel::SetBaseSpeed(double v) { options_.base_speed = std::max(v, 0.0); }

void PtuMotionModel::Halt() {
  // Target the stopping point: the braking distance down to the base speed, then at rest.
  const double b = std::min(options_.base_speed, options_.speed);
  const double v = std::abs(velocity_);
  const double stop = (velocity_ < 0 ? -1 : 1) * std::max(0.0, v * v - b * b) /
                      (2 * options_.acceleration);
  target_ = std::clamp(position_ + stop, options_.min_steps, options_.max_steps);
}

void PtuMotionModel::Advance(double dt) {
  // Integrate in 1 ms sub-steps: accelerate towards the target up to the speed limit and
  // brake when the stopping distance reaches the distance left (bang-bang control).
  const double a = options_.acceleration;
  const double vmax = options_.speed;
  const double base = std::min(options_.base_speed, vmax);
  double left = dt;
  while (left > 0) {
    const double h = std::min(left, 1e-3);
    left -= h;
    const double d = target_ - position_;
    if (std::abs(d) < 0.5 && std::abs(velocity_) <= a * h) {
      // At rest on the target, which nothing changes until the next command: the rest of
      // dt is spent here (a log replayed on its own clock starts ~1.5e9 s after 0).
      position_ = target_;
      velocity_ = 0;
      break;
    }
    const double dir = d > 0 ? 1.0 : -1.0;
    // Within the base speed the velocity changes at once (turning round included).
    if (std::abs(velocity_) <= base && velocity_ * dir < 0) velocity_ = 0;
    const double speed = std::abs(velocity_);
    // Distance to brake down to the base speed (then stop at once) after this sub-step.
    const double stopping = std::max(0.0, speed * speed - base * base) / (2 * a) + speed * h;
    double v_new;
    if (velocity_ * dir < 0) {
      v_new = velocity_ + dir * a * h;                        // brake, then turn round
    } else if (stopping < std::abs(d)) {
      v_new = dir * std::min(std::max(speed, base) + a * h, vmax);  // speed up
    } else {
      v_new = dir * std::max(base, speed - a * h);            // brake (to base)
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

double PtuMotionModel::TravelTime(double distance, double speed, double acceleration,
                                  double base_speed) {
  const double d = std::abs(distance);
  if (d == 0) return 0;
  const double b = std::min(base_speed, speed);
  // Ramps from b to the peak and back; cruise at `speed` when the move is long enough.
  if (d >= (speed * speed - b * b) / acceleration)
    return d / speed + (speed - b) * (speed - b) / (acceleration * speed);
  const double peak = std::sqrt(acceleration * d + b * b);
  return 2 * (peak - b) / acceleration;
}

double PtuMotionModel::TimeToPass(double distance, double covered, double speed,
                                  double acceleration, double base_speed) {
  const double d = std::abs(distance);
  const double x = std::clamp(std::abs(covered), 0.0, d);
  if (d == 0) return 0;
  const double b = std::min(base_speed, speed);
  // The same profile as TravelTime: ramp from b to `peak` over `ramp` steps, cruise, and
  // the mirror image down to rest.
  const double peak = d >= (speed * speed - b * b) / acceleration ? speed
                                                                   : std::sqrt(acceleration * d + b * b);
  const double ramp = (peak * peak - b * b) / (2 * acceleration);
  const auto ramp_time = [&](double s) { return (std::sqrt(b * b + 2 * acceleration * s) - b) / acceleration; };
  if (x <= ramp) return ramp_time(x);
  if (x <= d - ramp) return (peak - b) / acceleration + (x - ramp) / peak;
  return TravelTime(d, speed, acceleration, base_speed) - ramp_time(d - x);
}

}  // namespace lookout::devices
