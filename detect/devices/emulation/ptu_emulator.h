// An emulated PTU-D46/E46: speaks the ASCII protocol of ptu_protocol.h on a pseudo-terminal
// (posix_openpt) with a motion model per axis (speed, acceleration, limits), so that the
// driver, the tests and the demo run without the hardware. It can also be driven without a
// terminal through Feed() (the protocol core) for unit tests.
//
// Start() opens the pseudo-terminal, optionally links `link_path` to its slave side, and
// runs a thread that reads commands, replies, and moves the axes in time given by `clock`
// (seconds, monotonic; default std::chrono::steady_clock, a simulation may pass its own so
// that the unit moves in simulated time). Stop() (or the destructor) ends the thread,
// closes the terminal and removes the link.
//
// Faults: with `faults` (fault_schedule.h) the thread carries out the schedule's faults on
// FaultDevice::kPtu at the emulator clock's times: silence (as SetSilent), garbage,
// partial, damaged ("checksum") and slow replies (FaultInjector), disconnect (the
// terminal is closed and the link removed; at the fault's end a new terminal is opened
// behind the same link, echo and feedback back at their power-up defaults, the axes
// where they were; needs link_path).
//
// Thread safety: Start/Stop from one thread; the accessors, SetSilent and Feed may be
// called from any thread (one mutex guards the state).
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "detect/devices/emulation/emulator_port.h"
#include "detect/devices/emulation/fault_injector.h"
#include "detect/devices/ptu_motion_model.h"

namespace lookout::devices {

struct PtuEmulatorOptions {
  double resolution_arcsec = 185.1428;  // PR / TR, arc-seconds per step
  PtuAxisOptions pan;                   // defaults: +-3090 steps (+-158.9 deg)
  PtuAxisOptions tilt{-907, 604, 1000, 2000};  // -46.6 / +31.0 deg
  bool echo = true;                     // power-up default of the real unit
  bool verbose = true;                  // verbose feedback ("FV"), the power-up default
  std::string link_path;                // when set, a symlink to the slave device
  std::function<double()> clock;        // seconds; empty: steady_clock
  // Told, from the emulator's thread, of each reply before it goes to the terminal (+n),
  // and then of the part the terminal had no room for (-n: lost, as a real unit's would
  // be). Told before the write so that its reader cannot have the bytes before the count:
  // a simulation's clock holds its time while they are on their way (device_clock.h).
  std::function<void(std::ptrdiff_t bytes)> sending;
  // Told of the bytes it read from the terminal, once their replies are written.
  std::function<void(size_t bytes)> consumed;
  // Told when a fault unplugs the unit: the bytes still in the terminal, either way, are
  // gone with it (a simulation's clock stops waiting for them).
  std::function<void()> unplugged;
  std::shared_ptr<const FaultSchedule> faults;  // null: none
  // The longest the thread sleeps between looks at the clock [s, real time].
  double poll_interval_s = 0.002;

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

class PtuEmulator {
 public:
  explicit PtuEmulator(const PtuEmulatorOptions& options = {});
  ~PtuEmulator();
  PtuEmulator(const PtuEmulator&) = delete;
  PtuEmulator& operator=(const PtuEmulator&) = delete;

  // Opens the pseudo-terminal and starts the thread. Throws std::runtime_error on failure.
  void Start();
  void Stop();
  bool running() const { return port_.running(); }
  // The slave device (e.g. /dev/pts/5); empty before Start().
  std::string slave_path() const;

  // While silent, input is read and dropped and nothing is answered (a dead unit).
  void SetSilent(bool silent) { silent_ = silent; }

  double pan_steps() const;
  double tilt_steps() const;
  double pan_target_steps() const;
  long commands() const;  // commands executed so far
  // Faults of the schedule begun so far, per kind (FaultKind's order).
  std::array<long, kFaultKindCount> faults_injected() const { return injector_.injected(); }

  // The protocol core: consumes bytes from the host and returns the bytes the unit sends
  // back (echo and replies). Deferred replies ("A" waiting for motion) come from Poll().
  std::string Feed(std::string_view bytes);
  // Advances the axes to the clock's time and returns replies that became due.
  std::string Poll();

 private:
  double Now() const;
  void AdvanceLocked(double now);
  std::string ExecuteLocked(const std::string& token);
  std::string DrainLocked();
  void Run();

  PtuEmulatorOptions options_;
  mutable std::mutex mu_;
  PtuMotionModel pan_, tilt_;
  bool echo_, verbose_;
  bool slaved_ = false;        // 'S': positions wait for 'A'
  double pending_pan_ = 0, pending_tilt_ = 0;
  bool pending_pan_set_ = false, pending_tilt_set_ = false;
  bool awaiting_ = false;      // an 'A' is waiting for the axes to stop
  std::deque<std::string> queued_;  // tokens received while awaiting
  std::string token_;
  double last_time_ = -1;
  long commands_ = 0;

  std::atomic<bool> silent_{false};
  std::atomic<bool> fault_silent_{false};  // a scheduled silence
  FaultInjector injector_;
  // Last: destroyed first, so the serving thread has stopped before the rest goes.
  EmulatorPort port_{"PTU emulator", options_.link_path, &mu_};
};

}  // namespace lookout::devices
