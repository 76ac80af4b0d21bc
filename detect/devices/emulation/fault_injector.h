// What an emulator's thread does with a FaultSchedule (fault_schedule.h): which fault is on
// now (each counted once, at its onset), and its effect on the bytes going out: garbage
// before them, a cut, a damaged character (the PTU's "checksum" kind; the Hokuyo damages
// its sums itself), or a delay. Silence and disconnect are the emulator's to carry out
// (they concern its input and its terminal). Used by PtuEmulator and HokuyoEmulator.
//
// Thread safety: Update, Outgoing, Due and Clear from the emulator's thread only;
// injected() from any thread.
#pragma once

#include <array>
#include <atomic>
#include <deque>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>

#include "detect/devices/emulation/fault_schedule.h"

namespace lookout::devices {

class FaultInjector {
 public:
  // `schedule` may be null: never a fault.
  FaultInjector(std::shared_ptr<const FaultSchedule> schedule, FaultDevice device);

  // The fault active at `now`, or nullptr. The pointer is valid until the next Update.
  const Fault* Update(double now);
  // The bytes to put on the line now for `bytes` produced now, under the current fault.
  // Slow: held back and returned by Due() once late enough. Bytes produced while earlier
  // ones are held back wait behind them (order is kept).
  std::string Outgoing(double now, std::string bytes);
  // Held-back bytes whose time has come.
  std::string Due(double now);
  // Drops held-back bytes (the terminal went away).
  void Clear() { delayed_.clear(); }

  // Faults begun so far, per kind (FaultKind's order).
  std::array<long, kFaultKindCount> injected() const;

 private:
  std::shared_ptr<const FaultSchedule> schedule_;
  FaultDevice device_;
  std::optional<Fault> current_;
  double last_start_ = -1;  // the start of the last fault counted
  std::mt19937_64 rng_;
  std::deque<std::pair<double, std::string>> delayed_;  // (due time, bytes)
  std::array<std::atomic<long>, kFaultKindCount> injected_{};
};

}  // namespace lookout::devices
