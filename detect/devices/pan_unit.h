// What the runtime loop needs from a pan unit: command an absolute pan, read the current
// one, and know how fast it moves (for the predictive pointing rule). Implemented by
// PtuDriver (a real or emulated PTU on a serial line) and by fakes in tests.
//
// Contract: the calls never throw and never block much longer than the unit's reply
// timeout; a unit that does not answer makes them return false / nullopt, and the loop
// goes on. Angles are radians in the PTU mount frame, counter-clockwise positive.
// Thread safety: one caller at a time.
#pragma once

#include <optional>

namespace lookout::devices {

class PanUnit {
 public:
  virtual ~PanUnit() = default;
  // Starts a move to `pan_rad` (clamped to the unit's limits). False when not acknowledged.
  virtual bool CommandPan(double pan_rad) = 0;
  // The current pan, or nullopt when the unit does not answer.
  virtual std::optional<double> ReadPan() = 0;
  // Speed limit and acceleration of the pan axis, rad/s and rad/s^2.
  virtual double pan_speed_rad_s() const = 0;
  virtual double pan_acceleration_rad_s2() const = 0;
  // Base (start-up) speed: speeds up to it change at once (PTU-D46 manual 4.4.5).
  virtual double pan_base_speed_rad_s() const { return 0; }
  // One cycle of a loop: the ReadPan and CommandPan calls between BeginCycle() and
  // EndCycle() together wait at most one reply timeout, so that a slow unit delays the
  // loop's next scan by at most that much (PtuDriver: a call that would start with less
  // than half of it left fails fast instead, the unit untouched). Default: no budget.
  virtual void BeginCycle() {}
  virtual void EndCycle() {}
};

}  // namespace lookout::devices
