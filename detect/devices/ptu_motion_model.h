// Motion model of one pan-tilt axis: time-optimal moves to a target position under a
// speed limit and a constant acceleration (a trapezoidal, or for short moves triangular,
// velocity profile), between position limits. As on the PTU-D46 (manual 4.4.5), speeds up
// to the base (start-up) speed change instantly; only speeds above it are ramped, so a
// unit reverses by braking down to the base speed, not to rest. Units are the unit's steps, steps/s and
// steps/s^2, as in the PTU protocol (PP, PS, PA). Used by the PTU emulator to move its
// axes and by the predictive pointing rule to know when the unit will arrive.
//
// Thread safety: none; a model is owned by one thread (the emulator locks around it).
#pragma once

namespace lookout::devices {

struct PtuAxisOptions {
  double min_steps = -3090;   // PN / TN
  double max_steps = 3090;    // PX / TX
  double speed = 1800;        // PS, steps/s (1800 x 185.1428" = 92.6 deg/s)
  double acceleration = 4000; // PA, steps/s^2 (206 deg/s^2)
  double base_speed = 0;      // PB, steps/s (the D46's default is 1000); 0: ramps from rest

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

class PtuMotionModel {
 public:
  explicit PtuMotionModel(const PtuAxisOptions& options = {});

  // Requires min_steps <= target <= max_steps (the caller replies "!" otherwise).
  void SetTarget(double steps);
  void SetSpeed(double steps_per_s);        // > 0
  void SetAcceleration(double steps_per_s2); // > 0
  void SetBaseSpeed(double steps_per_s);     // >= 0
  void Halt();                               // decelerate to a stop now
  // Moves the axis forward by dt seconds.
  void Advance(double dt);

  double position() const { return position_; }
  double velocity() const { return velocity_; }
  double target() const { return target_; }
  bool moving() const { return velocity_ != 0 || position_ != target_; }
  const PtuAxisOptions& options() const { return options_; }

  // Time to travel `distance` steps starting and ending at rest.
  static double TravelTime(double distance, double speed, double acceleration,
                           double base_speed = 0);
  // Time at which such a move of `distance` steps has covered `covered` steps (clamped to
  // [0, |distance|]): the predictive rule's time to pass a point on the way.
  static double TimeToPass(double distance, double covered, double speed, double acceleration,
                           double base_speed = 0);

 private:
  PtuAxisOptions options_;
  double position_ = 0;
  double velocity_ = 0;
  double target_ = 0;
};

}  // namespace lookout::devices
