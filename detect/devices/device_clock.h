// The clock the instrument drivers (PtuDriver, HokuyoDriver, through SerialLine) measure
// their reply timeouts, reconnect intervals and scan stamps with. Default (no clock given):
// std::chrono::steady_clock. A simulation may pass its own, e.g. a soak
// (tools/run/soak_session.h) whose simulated time runs faster than real time while the
// drivers wait and stands still while the loop computes.
//
// Contract: Now() is monotonic; RealFor(d) is how long to wait in real time for d of this
// clock to pass (steady: d itself). Thread safety: an implementation must allow Now() from
// any thread.
#pragma once

#include <chrono>

namespace lookout::devices {

class DeviceClock {
 public:
  using Clock = std::chrono::steady_clock;
  virtual ~DeviceClock() = default;
  virtual Clock::time_point Now() const = 0;
  virtual Clock::duration RealFor(Clock::duration d) const = 0;
};

}  // namespace lookout::devices
