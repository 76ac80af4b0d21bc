// `lookout soak`: the whole robot loop of `lookout run` with a live laser (HokuyoDriver ->
// GridLaserSource -> RobotRuntime's tracking and pointing -> PtuDriver) on the emulated
// UTM-30LX and PTU-D46, each served on its own pseudo-terminal (behind a link, so that a
// replugged unit is found again) and each carrying out a FaultSchedule
// (detect/devices/emulation/fault_schedule.h), for hours of simulated time, faster than real
// time; and what came of it (SoakReport).
//
// Time: a simulated clock (a devices::DeviceClock) that runs time_scale times faster than
// real time, except that it never runs past what a participant has not seen yet: each
// emulator's thread (a scan period), the loop's thread (inside a driver call: 5 ms, and
// time stands still while the driver computes rather than waits; between calls:
// compute_lead_s), the laser emulator's next scan (time waits at its moment until the
// scan is queued), and, while a driver waits on a link, the bytes already on their way on
// it in either direction (until their reader has them; device_clock.h's Sent / Received
// hooks and the emulators' sending / consumed callbacks). A thread kept off the CPU, or a
// pseudo-terminal's kernel hand-over delayed by the machine's load, thus holds time back
// instead of becoming a device's timeout. The drivers themselves run unchanged, on real
// terminals, with real blocking reads. The loop's own computing between calls runs on
// simulated time (up to compute_lead_s a cycle): relative to its sensors it runs
// time_scale times slower than on the robot and skips scans as a slow computer would.
//
// Measures (simulated seconds):
//  - stall: for each gap between two consecutive laser cycles that no laser fault
//    overlaps, the time spent waiting in driver calls (ReadScan and the PTU's calls);
//    the longest must stay within one scan period plus the longer driver timeout: a faulty
//    PTU costs the loop at most one timeout, the laser at most one wait;
//  - laser recovery: from a laser fault's end to the next scan;
//  - PTU recovery ("back in use"): from a PTU fault's end to the first cycle whose ReadPan
//    answered; within one reconnect interval plus one scan period (the loop asks the unit
//    once per scan, so a retry that the interval allows waits up to a period for its call);
//  - every fault must have recovered before the next one starts;
//  - resident memory (VmRSS of /proc/self/status) after the first simulated hour (or at
//    half the run when shorter) and at the end: within max_rss_growth of the first.
//
// Thread safety: one soak at a time per thread; it starts the emulators' threads.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

#include "common/progress.h"
#include "detect/devices/emulation/fault_schedule.h"
#include "detect/devices/hokuyo_driver.h"
#include "datasets/scenario.h"

namespace lookout::run {

struct SoakOptions {
  double simulated_s = 8 * 3600.0;
  double time_scale = 20;                // simulated seconds per real second
  // How simulated time runs while the loop computes between driver calls:
  //  - kScaled: time_scale times faster (the loop is then time_scale times slower relative
  //    to its sensors than on the robot: a cycle every ~65 ms at 40x, it skips scans as a
  //    slow computer would; the fastest soak, ~40 min for 8 hours);
  //  - kReal: at real speed (this computer's time is the robot's: a cycle costs its own
  //    1-2 ms and the loop handles about every scan; the wall time is about cycles x the
  //    real cost of a cycle, 3-17 ms here with the emulators' hand-overs: hours);
  //  - kPaused: not at all (every scan handled, compute for free; as slow as kReal).
  enum class ComputeTime { kScaled, kReal, kPaused };
  ComputeTime compute_time = ComputeTime::kScaled;
  // How far simulated time may run ahead of the loop's thread inside a driver call [s].
  double loop_lead_s = 0.005;
  // ...and while it computes between driver calls [s] (a few scan periods).
  double compute_lead_s = 0.1;
  // Bytes a device sent hold simulated time (a loop lead past their sending) while the
  // loop waits on that device and they are still in the kernel (a pseudo-terminal hands
  // them over in a worker thread whose delay, times the scale, would be a timeout); after
  // this long in real time they count as lost [s]. The unplugging and a failed write tell
  // the clock of the bytes they destroy, so this is a guard, not a count: 0.1 s gave up
  // on bytes still in a loaded machine's kernel (94-205 times in 6 simulated minutes at
  // load 11, some then a healthy device's timeout); 1 s, none in the same runs.
  double transit_cap_real_s = 1.0;
  devices::FaultScheduleOptions faults;  // every_s 5 by default
  datasets::ScenarioKind scenario = datasets::ScenarioKind::kStatic;  // replayed in a loop
  uint64_t scenario_seed = 1;
  double scan_rate_hz = 40;              // the UTM-30LX's
  int laser_cluster = 1;                 // steps per range (MD's cluster count), 1..99
  // Simulated milliseconds (the robot's values, `lookout run`'s defaults).
  int laser_timeout_ms = 200;
  int laser_reconnect_interval_ms = 1000;
  int ptu_timeout_ms = 200;
  int ptu_reconnect_interval_ms = 1000;
  double rss_first_s = 3600;             // the first RSS sample (half the run when shorter)
  double max_rss_growth = 0.10;          // end RSS within this fraction of the first sample
  double progress_every_s = 60;          // simulated seconds between progress reports

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

struct SoakReport {
  double simulated_s = 0;
  double wall_s = 0;
  double time_scale = 0;
  std::string compute_time;    // SoakOptions::compute_time's word
  long cycles = 0;
  double held_back_s = 0;      // simulated time the clock waited for a lagging emulator thread
  long transits_given_up = 0;  // sent bytes that never reached the driver within transit_cap_real_s
  double scan_period_s = 0, laser_timeout_s = 0, laser_reconnect_s = 0;
  double ptu_timeout_s = 0, ptu_reconnect_s = 0;
  // Faults begun, per device and kind (FaultKind's order), as counted by the emulators.
  std::array<long, devices::kFaultKindCount> laser_faults{}, ptu_faults{};
  long faults_checked = 0;     // faults that ended before the run did (their recovery judged)
  long recoveries = 0;         // ...whose device came back before the next fault began
  std::vector<std::string> unrecovered;  // "ptu silence at 125.0 s: ..." (at most 20)
  double max_stall_s = 0, stall_bound_s = 0, stall_at_s = 0;
  double longest_laser_call_s = 0, longest_ptu_call_s = 0;  // one driver call, any time
  std::string stall_after;
  double stall_ptu_s = 0;      // of the longest stall, the time in PTU calls     // the last fault that began before the longest stall
  double max_cycle_gap_s = 0;  // raw, compute included, gaps that no laser fault overlaps
  double max_laser_recovery_s = 0, laser_recovery_bound_s = 0;
  double max_ptu_recovery_s = 0, mean_ptu_recovery_s = 0, ptu_recovery_bound_s = 0;
  std::array<double, devices::kFaultKindCount> max_laser_recovery_by_kind{}, max_ptu_recovery_by_kind{};
  double rss_first_at_s = 0;
  long rss_first_kb = 0, rss_end_kb = 0;
  double rss_growth = 0;       // (end - first) / first
  devices::HokuyoStats laser;
  long ptu_timeouts = 0, ptu_reconnects = 0, ptu_failed_cycles = 0;
  long ptu_budget_skips = 0;   // PTU calls not started: the cycle's timeout was spent
  std::vector<std::string> failures;  // criteria not met; empty: passed
  bool passed() const { return failures.empty(); }

  nlohmann::json ToJson() const;
};

// Runs the soak. Throws std::invalid_argument for bad options and std::runtime_error when
// the emulators cannot start or the laser never answers.
SoakReport RunSoak(const SoakOptions& options, const ProgressCallback& progress = {});

// "real" | "scaled" | "paused"; throws std::invalid_argument naming the word.
SoakOptions::ComputeTime ParseComputeTime(const std::string& word);
const char* ToString(SoakOptions::ComputeTime c);

// VmRSS of /proc/self/status in KiB (0 when unreadable).
long ResidentKiB();

}  // namespace lookout::run
