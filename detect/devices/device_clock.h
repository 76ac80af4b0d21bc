// The clock the instrument drivers (PtuDriver, HokuyoDriver, through SerialLine) measure
// their reply timeouts, reconnect intervals and scan stamps with. Default (no clock given):
// std::chrono::steady_clock. A simulation may pass its own, e.g. a soak
// (tools/run/soak_session.h) whose simulated time runs faster than real time while the
// drivers wait and stands still while the loop computes.
//
// Contract: Now() is monotonic; RealFor(d) is how long to wait in real time for d of this
// clock to pass (steady: d itself). Thread safety: an implementation must allow Now() from
// any thread.
//
// Waiting / Sent / Received / Discarded: the line (SerialLine) reports when it starts and
// stops waiting for bytes, the bytes it writes to the device (told before the write, so that
// the device cannot have them before the count) and took from it, and each
// time it dropped what was pending (on open and DiscardInput), so that a
// simulated clock can hold its time while bytes a device already sent are still in the
// operating system, in either direction. Why: a pseudo-terminal hands written bytes to the reader in a kernel
// worker; its scheduling delay (measured up to ~5 ms on a loaded 2-core machine) times a
// clock running 40x faster than real is a 200 ms timeout of a healthy device. Steady
// clock: nothing to do.
#pragma once

#include <chrono>
#include <cstddef>

namespace lookout::devices {

class DeviceClock {
 public:
  using Clock = std::chrono::steady_clock;
  virtual ~DeviceClock() = default;
  virtual Clock::time_point Now() const = 0;
  virtual Clock::duration RealFor(Clock::duration d) const = 0;
  virtual void Waiting(bool /*waiting*/) const {}
  virtual void Sent(size_t /*bytes*/) const {}
  virtual void Received(size_t /*bytes*/) const {}
  virtual void Discarded() const {}
};

}  // namespace lookout::devices
