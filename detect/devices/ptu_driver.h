// Driver for a FLIR (Directed Perception) PTU-D46/E46 over a serial line (Boost.Asio
// serial_port; a pseudo-terminal from PtuEmulator works the same way). Protocol:
// ptu_protocol.h. Positions are in the unit's steps; radians are converted with the
// configured resolution (arc-seconds per step, 185.1428 for a D46 at the default step
// mode).
//
// Every exchange writes one command and waits at most `timeout_ms` for its reply line.
// After a timeout or an I/O error the connection is closed; the next call reconnects,
// but no more often than every `reconnect_interval_ms`, and fails fast in between, so a
// dead unit costs a caller at most one timeout per interval. When timeout_ms is shorter
// than the interval, the interval counts from the start of the exchange that got no
// answer (for a failed reconnect, from the reconnect's start), not from its timeout: the
// unit was last asked then, so a unit that comes back is in use again within one interval
// of its return (plus the wait for the caller's next call), never interval + timeout.
//
// A loop's cycle (PanUnit::BeginCycle/EndCycle) shares one timeout among its calls: every
// exchange in it, a reconnect's included, waits at most until the cycle's start plus
// timeout_ms (running out then is a timeout as any other), and one that would start with
// less than half of timeout_ms left is not started (the call fails fast, not counted as a
// timeout, the connection kept). So a unit that answers in more than half its timeout
// gets its ReadPan each cycle and its CommandPan not; one that answers faster, both.
// A reconnect's handshake that runs out of a cycle's time this way is not a failure
// either: the line stays open and the next call goes on with the handshake where it
// stopped, without waiting for the reconnect interval (before this, a slow handshake cut by
// the cycle's budget closed the line and cost a whole interval more).
//
// Thread safety: none; one thread uses a driver.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "detect/devices/pan_unit.h"
#include "detect/devices/device_clock.h"
#include "detect/devices/serial_line.h"

namespace lookout::devices {

struct PtuDriverOptions {
  std::string device;                   // e.g. /dev/ttyUSB0 or the emulator's pty / link
  unsigned baud_rate = 9600;            // the D46's default
  int timeout_ms = 200;                 // per reply
  int reconnect_interval_ms = 1000;
  double resolution_arcsec = 185.1428;  // pan and tilt steps
  int pan_direction = 1;                // +1: positive steps turn counter-clockwise
  bool query_limits = true;             // read PN/PX on connect (else the fields below)
  long pan_min_steps = -3090;
  long pan_max_steps = 3090;
  double pan_speed_steps = 1800;        // PS written on connect when > 0
  double pan_acceleration_steps = 4000; // PA written on connect when > 0
  double pan_base_speed_steps = 1000;   // PB written on connect when > 0 (the D46 default)

  // Timeouts, reconnect intervals (and scan stamps) on this clock; null: steady_clock.
  std::shared_ptr<const DeviceClock> clock;

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

// The unit answered "! message".
class PtuError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// No reply in time, the device could not be opened, or the line failed.
class PtuTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// A call not started because its cycle's time was spent (see above); the line is kept.
class PtuBudgetSkip : public PtuTimeout {
 public:
  using PtuTimeout::PtuTimeout;
};

class PtuDriver : public PanUnit {
 public:
  explicit PtuDriver(const PtuDriverOptions& options);
  ~PtuDriver() override;

  // Opens the device, turns echo off and terse feedback on, reads the limits and writes
  // speed and acceleration. Throws PtuTimeout (cannot open / no answer) or PtuError.
  // After a PtuBudgetSkip the line stays open and the next Connect goes on from the
  // handshake's next step; after any other failure the line is closed.
  void Connect();
  void Close();
  // The line is open and its handshake complete.
  bool connected() const;

  // One exchange: sends `command` and returns the reply text after '*'. Reconnects first
  // when needed (rate-limited). Throws PtuError on "!", PtuTimeout otherwise.
  std::string Exchange(const std::string& command);

  void SetPanSteps(long steps);
  long PanSteps();
  void SetTiltSteps(long steps);
  long TiltSteps();
  void SetPanSpeed(long steps_per_s);
  long PanSpeed();
  void SetPanAcceleration(long steps_per_s2);
  void Halt();
  // Waits for the axes to finish (the 'A' command) up to `timeout_ms`.
  void Await(int timeout_ms);

  long pan_min_steps() const { return pan_min_; }
  long pan_max_steps() const { return pan_max_; }
  double StepsToRadians(double steps) const;
  long RadiansToSteps(double rad) const;

  // PanUnit: never throw.
  bool CommandPan(double pan_rad) override;
  std::optional<double> ReadPan() override;
  double pan_speed_rad_s() const override;
  double pan_acceleration_rad_s2() const override;
  double pan_base_speed_rad_s() const override;
  void BeginCycle() override;
  void EndCycle() override;

  long timeouts() const { return timeouts_; }
  long reconnects() const { return reconnects_; }
  long budget_skips() const { return budget_skips_; }  // calls not started: cycle's time spent

 private:
  std::string ExchangeOnce(const std::string& command, int timeout_ms);
  void EnsureConnected();
  // Closes after a failure; the retry interval counts from `asked` (when the timeout is
  // shorter than the interval, else from now).
  void Drop(SerialLine::Clock::time_point asked);

  PtuDriverOptions options_;
  SerialLine line_;
  bool ever_connected_ = false;
  int handshake_steps_done_ = 0;                      // of the open line's handshake; -1: complete
  SerialLine::Clock::time_point attempt_start_{};     // of the open line's connect
  long pan_min_, pan_max_;
  double speed_steps_, accel_steps_;
  long timeouts_ = 0;
  long reconnects_ = 0;
  long budget_skips_ = 0;
  std::optional<SerialLine::Clock::time_point> cycle_deadline_;  // inside a cycle
};

}  // namespace lookout::devices
