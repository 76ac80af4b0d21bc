// A fault schedule for the instrument emulators (PtuEmulator, HokuyoEmulator): when, on
// which device, which fault and for how long, so that a soak (tools/run/soak_session.h)
// and the driver tests can make a unit misbehave the way real ones do, reproducibly.
//
// Kinds (what the emulator does while the fault lasts):
//   silence     input is read and dropped, nothing is sent (a dead unit or cut cable);
//   garbage     a burst of random bytes goes out before each reply or scan (line noise);
//   partial     each reply or scan is cut at a random point, its tail never sent;
//   checksum    the Hokuyo sends every scan data line with a wrong sum; the PTU, whose
//               protocol has no sums, sends each reply with one character damaged
//               (a digit becomes 'x', the '*'/'!' marker '#'), as a bit error would;
//   disconnect  the pseudo-terminal is closed (the link to it removed) and a new one is
//               opened behind the same link when the fault ends (a USB unplug / replug;
//               the unit's protocol state is reset, its axes keep their positions);
//   slow        every reply and scan goes out delay_s late (drawn per fault between
//               min_delay_s and max_delay_s: by default on both sides of the drivers'
//               200 ms timeout, so some slow replies are merely late and some time out).
//
// Drawn schedule: fault k (k = 0, 1, ...) starts at first_s + k * every_s of the
// emulator's clock and lasts uniformly min_duration_s..max_duration_s (< every_s: faults
// never overlap); its (kind, device) comes from a bag of every combination of `kinds` x
// `devices`, shuffled afresh for each round, so that each combination occurs once in every
// kinds.size() * devices.size() faults. Everything about fault k is a pure function of
// (seed, k): SplitMix64 and mt19937_64, whose outputs the C++ standard fixes, so a
// schedule is the same on every platform and can be queried at any time in O(1).
// Explicit schedule: `faults` (for tests), used as given (sorted by start; they must not
// overlap on one device).
//
// Thread safety: a FaultSchedule is immutable once built; any thread may query it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lookout::devices {

enum class FaultKind { kSilence, kGarbage, kPartial, kChecksum, kDisconnect, kSlow };
inline constexpr int kFaultKindCount = 6;
inline constexpr std::array<FaultKind, kFaultKindCount> kAllFaultKinds = {
    FaultKind::kSilence, FaultKind::kGarbage, FaultKind::kPartial,
    FaultKind::kChecksum, FaultKind::kDisconnect, FaultKind::kSlow};
// "silence", "garbage", "partial", "checksum", "disconnect", "slow".
const char* ToString(FaultKind kind);
// The inverse; throws std::invalid_argument naming the word and the choices.
FaultKind ParseFaultKind(const std::string& word);

enum class FaultDevice { kLaser, kPtu };
const char* ToString(FaultDevice device);  // "laser", "ptu"

struct Fault {
  double start_s = 0;     // emulator clock
  double duration_s = 0;
  FaultKind kind = FaultKind::kSilence;
  FaultDevice device = FaultDevice::kLaser;
  double delay_s = 0;     // slow: how late each reply is
  uint64_t seed = 0;      // the fault's own random bytes and cut points
  double end_s() const { return start_s + duration_s; }
};

struct FaultScheduleOptions {
  uint64_t seed = 1;
  double every_s = 5;          // a fault starts every every_s seconds
  double first_s = 5;          // the first one (gives the devices time to start)
  double min_duration_s = 0.5;
  double max_duration_s = 2.0;
  double min_delay_s = 0.05;   // slow replies
  double max_delay_s = 0.4;
  std::vector<FaultKind> kinds{kAllFaultKinds.begin(), kAllFaultKinds.end()};
  std::vector<FaultDevice> devices{FaultDevice::kLaser, FaultDevice::kPtu};
  std::vector<Fault> faults;   // explicit: when not empty, exactly these (drawing is off)

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

class FaultSchedule {
 public:
  explicit FaultSchedule(const FaultScheduleOptions& options);

  // The fault on `device` active at time t (start_s <= t < end_s), or nullopt.
  std::optional<Fault> Active(FaultDevice device, double t) const;
  // Every fault (any device) starting in [from_s, to_s), in order of start.
  std::vector<Fault> Between(double from_s, double to_s) const;
  // Whether `kind` can occur on `device` (an emulator that must disconnect needs a link).
  bool MayInject(FaultKind kind, FaultDevice device) const;

  const FaultScheduleOptions& options() const { return options_; }

 private:
  Fault Drawn(long k) const;

  FaultScheduleOptions options_;
};

}  // namespace lookout::devices
