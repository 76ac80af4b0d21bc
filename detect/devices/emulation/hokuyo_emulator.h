// An emulated Hokuyo UTM-30LX: speaks SCIP 2.0 (scip_protocol.h) on a pseudo-terminal
// (posix_openpt), so that the driver, the tests and the demo run without the hardware. It
// can also be driven without a terminal through Feed() and Poll() (the protocol core).
//
// Commands answered: SCIP2.0, VV, PP, II, BM, QT, RS, GD, MD (3-char encoding; GS/MS and
// the others get status "0E", this emulator's "unknown command" answer). Status codes:
// "00" ok; "02" BM with the laser already on; "10" GD with the laser off; "01".."07" a
// GD/MD parameter that is not a number or out of range (start, end, cluster, end out of
// range, end < start, interval, scans; the specification's order); "50" a GD after the
// scan source ran dry. MD turns the laser on, answers "00" and then sends one scan block
// (status "99") every (interval + 1) / scan_rate_hz seconds of the emulator's clock,
// echoing the remaining-scan count in place of nn (00 = unlimited); QT and RS end it.
//
// The ranges come from `source(t, &scan)`, called with the emulator clock's time when a
// scan is due; returning false means no more scans (MD then stays quiet, GD answers
// "50"). Step s (AMIN..AMAX) reads the scan's beam nearest to its bearing
// (s - AFRT) * 2 pi / ARES, so a 1081-beam, -135..+135 deg scan maps one to one. Beam
// kinds become the sensor's codes: a hit -> millimetres (below DMIN: error code 1, above
// DMAX: 65533), no return -> 65533 (> DMAX), invalid or no beam at that bearing -> 1.
// With a cluster count > 1 a value is the cluster's smallest valid reading (else the
// first step's code), as the sensor reports. Without a source every step reads
// 1000 + step mm. The scan's own timestamp is ignored: the emulator sends its clock in ms
// since Start (24 bits, wrapping), as the sensor sends its own timer.
//
// Start() opens the pseudo-terminal, optionally links `link_path` to its slave side, and
// runs a thread that reads commands, replies, and streams MD scans. Output waits in a
// queue when the terminal is full; a due scan that would push the queue past
// `max_queued_bytes` is dropped whole (counted) rather than cut, so a reader that falls
// behind loses scans but never sees half of one. Stop() (or the destructor) ends the
// thread, closes the terminal and removes the link; a later Start() is a power cycle
// (laser off, no MD).
//
// Faults: with `faults` (fault_schedule.h) the thread carries out the schedule's faults on
// FaultDevice::kLaser at the emulator clock's times: silence (as SetSilent), garbage,
// partial and slow output (FaultInjector), checksum (every scan data line gets a wrong
// sum), disconnect (the terminal is closed and the link removed; at the fault's end a
// new terminal is opened behind the same link and the sensor's state is reset, as after
// a USB replug; needs link_path).
//
// Thread safety: Start/Stop from one thread; the accessors, SetSilent, SetCorruptEvery,
// Feed and Poll may be called from any thread (one mutex guards the state). `source` and
// `clock` are called with that mutex held, from the emulator's thread (or Feed/Poll's
// caller); they must not call back into the emulator.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "common/laser_scan.h"
#include "detect/devices/emulation/emulator_port.h"
#include "detect/devices/emulation/fault_injector.h"

namespace lookout::devices {

struct HokuyoEmulatorOptions {
  // PP values; the defaults are the UTM-30LX's.
  int min_step = 0;            // AMIN
  int max_step = 1080;         // AMAX
  int front_step = 540;        // AFRT
  int steps_per_turn = 1440;   // ARES
  int min_range_mm = 23;       // DMIN
  int max_range_mm = 60000;    // DMAX (must stay below the no-return code 65533)
  double scan_rate_hz = 40.0;  // SCAN = 60 * rate (rpm)
  std::string serial = "H0000001";
  std::string link_path;       // when set, a symlink to the slave device
  std::function<double()> clock;  // seconds, monotonic; empty: steady_clock
  // Told, from the emulator's thread, of the bytes it queues for the terminal (+n: on their
  // way, whether or not the terminal has room yet) and of queued bytes it drops unsent
  // (-n: silence, unplugging). A simulation's clock holds its time while bytes are on their
  // way and their reader waits (device_clock.h).
  std::function<void(std::ptrdiff_t bytes)> sending;
  // Told of the bytes it read from the terminal, once their replies are queued; and of
  // the clock's time of its next scan (+inf: none due, not streaming or silent).
  std::function<void(size_t bytes)> consumed;
  // Told when a fault unplugs the unit: the bytes still in the terminal, either way, are
  // gone with it (a simulation's clock stops waiting for them).
  std::function<void()> unplugged;
  std::function<void(double t)> next_event;
  std::function<bool(double t, LaserScan* scan)> source;  // empty: 1000 + step mm
  size_t max_queued_bytes = 64 * 1024;
  std::shared_ptr<const FaultSchedule> faults;  // null: none
  // The longest the thread sleeps between looks at the clock [s, real time]: below the
  // scan period when the clock runs faster than real time (a soak).
  double poll_interval_s = 0.002;

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

class HokuyoEmulator {
 public:
  static constexpr uint32_t kNoReturnCode = 65533;
  static constexpr uint32_t kErrorCode = 1;

  explicit HokuyoEmulator(const HokuyoEmulatorOptions& options = {});
  ~HokuyoEmulator();
  HokuyoEmulator(const HokuyoEmulator&) = delete;
  HokuyoEmulator& operator=(const HokuyoEmulator&) = delete;

  // Opens the pseudo-terminal and starts the thread. Throws std::runtime_error on failure.
  void Start();
  void Stop();
  bool running() const { return port_.running(); }
  // The slave device (e.g. /dev/pts/5); empty before Start().
  std::string slave_path() const;

  // While silent, input is read and dropped and nothing is sent (a dead unit). An active
  // MD stream resumes when the silence ends, as a sensor whose cable came back would.
  void SetSilent(bool silent) { silent_ = silent; }
  // For tests: every n-th scan data line sent gets a wrong sum (0 = never).
  void SetCorruptEvery(int n) { corrupt_every_ = n; }

  bool laser_on() const;
  bool streaming() const;   // an MD is active
  long commands() const;    // command lines executed
  long scans_sent() const;  // GD and MD scan blocks produced
  long scans_dropped() const;  // MD scans dropped because the terminal was full
  // Faults of the schedule begun so far, per kind (FaultKind's order).
  std::array<long, kFaultKindCount> faults_injected() const { return injector_.injected(); }

  // The protocol core: consumes bytes from the host and returns what the sensor sends
  // back. MD scan blocks come from Poll().
  std::string Feed(std::string_view bytes);
  // Returns the MD scan block that became due at the clock's time, if any (at most one
  // per call; when the clock jumped past several periods the missed ones are skipped).
  std::string Poll();
  // The clock's time at which Poll() will return the next scan (+inf: none).
  double NextScanDue() const;

 private:
  double Now() const;
  std::string ExecuteLocked(const std::string& line);
  // Fills `values` for steps [start, end] with `cluster`; false when the source is dry.
  bool ScanLocked(double now, int start, int end, int cluster, std::vector<uint32_t>* values);
  uint32_t StepValue(const LaserScan& scan, int step) const;
  std::string ScanDataLocked(double now, const std::vector<uint32_t>& values);
  void ResetLocked();
  void Run();

  HokuyoEmulatorOptions options_;
  mutable std::mutex mu_;
  std::string line_;
  bool laser_on_ = false;
  bool md_active_ = false;
  int md_start_ = 0, md_end_ = 0, md_cluster_ = 1, md_interval_ = 0;
  int md_remaining_ = 0;  // -1: unlimited
  std::string md_echo_;   // the MD command line, nn replaced per scan
  double next_scan_ = 0;
  bool exhausted_ = false;
  double t0_ = 0;         // the clock at construction / Start: timestamp 0
  long commands_ = 0;
  long scans_sent_ = 0;
  long scans_dropped_ = 0;
  long data_lines_ = 0;   // scan data lines sent, for SetCorruptEvery
  LaserScan scan_;  // scratch

  std::atomic<bool> silent_{false};
  std::atomic<bool> fault_silent_{false};   // a scheduled silence
  std::atomic<bool> fault_corrupt_{false};  // a scheduled checksum fault
  std::atomic<int> corrupt_every_{0};
  FaultInjector injector_;
  // Last: destroyed first, so the serving thread has stopped before the rest goes.
  EmulatorPort port_{"Hokuyo emulator", options_.link_path, &mu_};
};

}  // namespace lookout::devices
