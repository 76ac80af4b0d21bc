// Driver for a Hokuyo UTM-30LX (or another SCIP 2.0 URG) over a serial line (Boost.Asio
// serial_port; the sensor's USB port is a CDC ACM serial device, and a pseudo-terminal
// from HokuyoEmulator works the same way). Protocol: scip_protocol.h.
//
// Connect() sends SCIP2.0, QT (ends a stream left running by an earlier client), PP (reads
// AMIN/AMAX/ARES/AFRT/DMIN/DMAX/SCAN), BM (laser on), then MD (continuous scans, unlimited);
// ReadScan() then returns one scan per call as they stream in (by default the newest one
// received, see newest_only). ReadScan() also connects on its first call, so a runtime
// loop needs nothing else.
//
// Every wait is bounded by `timeout_ms`. After a timeout or an I/O error the connection is
// closed; the next call reconnects, but no more often than every `reconnect_interval_ms`,
// and fails fast in between, so a dead sensor costs a caller at most one timeout per
// interval (the PtuDriver policy; a failed reconnect counts the interval from its start).
// A scan whose sums do not match (or that is malformed)
// is skipped and counted, and the read goes on with the next one within the same timeout.
//
// Output: LaserScan with start_angle = (start_step - AFRT) * 2 pi / ARES (the first
// step of the first cluster; start_step is AMIN by default), angle_increment =
// cluster * 2 pi / ARES, counter-clockwise; min_range / max_range = DMIN / DMAX in metres;
// ranges in metres, NaN for the sensor's error codes (values below DMIN), +inf for values
// above DMAX (no return); timestamp = the driver clock (steady_clock by default) in seconds when the scan was
// received (the sensor's own ms timer is last_sensor_timestamp_ms()); laser_pose and
// robot_pose are zero: the caller composes the mount and the odometry.
//
// Thread safety: none; one thread uses a driver.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/laser_scan.h"
#include "detect/devices/device_clock.h"
#include "detect/devices/serial_line.h"

namespace lookout::devices {

struct HokuyoDriverOptions {
  std::string device;              // e.g. /dev/ttyACM0 or the emulator's pty / link
  unsigned baud_rate = 115200;     // ignored by USB (and by a pseudo-terminal)
  int timeout_ms = 200;            // per reply and per scan (scans come every 25 ms)
  int reconnect_interval_ms = 1000;
  int start_step = -1;             // -1: AMIN from PP
  int end_step = -1;               // -1: AMAX from PP
  int cluster = 1;                 // steps per value, 1..99
  int scan_interval = 0;           // MD: skip this many scans between those sent, 0..9
  // ReadScan returns the newest complete scan already received and drops older ones
  // (counted as stale), so that a caller slower than 40 Hz gets fresh scans instead of
  // an ever older backlog. false: every scan, in order.
  bool newest_only = true;

  // Timeouts, reconnect intervals (and scan stamps) on this clock; null: steady_clock.
  std::shared_ptr<const DeviceClock> clock;

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

// What PP reported.
struct HokuyoParameters {
  std::string model;
  int min_step = 0, max_step = 0, front_step = 0, steps_per_turn = 0;
  int min_range_mm = 0, max_range_mm = 0;
  int scan_rpm = 0;
};

struct HokuyoStats {
  long scans = 0;            // scans returned by ReadScan
  long checksum_errors = 0;  // scans skipped for a sum mismatch
  long malformed = 0;        // scans skipped as malformed (bad length, bad characters)
  long timeouts = 0;         // waits that ran out
  long reconnects = 0;       // successful connects after the first
  long stale = 0;            // good scans dropped for a newer one (newest_only)
};

// The sensor answered with an error status (or an unusable PP).
class HokuyoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// No reply in time, the device could not be opened, or the line failed.
class HokuyoTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class HokuyoDriver {
 public:
  explicit HokuyoDriver(const HokuyoDriverOptions& options);
  ~HokuyoDriver();
  HokuyoDriver(const HokuyoDriver&) = delete;
  HokuyoDriver& operator=(const HokuyoDriver&) = delete;

  // Opens the device and starts continuous scanning (see above). Throws HokuyoTimeout
  // (cannot open / no answer) or HokuyoError (error status, bad PP, steps outside
  // AMIN..AMAX).
  void Connect();
  // Sends QT (best effort, never blocks) and closes the line.
  void Close();
  bool connected() const;

  // The next scan, waiting at most timeout_ms. Reconnects first when needed (rate-limited,
  // see above). False on a timeout, an I/O error, or while waiting to reconnect (then
  // without I/O); last_error() says why. Never throws.
  bool ReadScan(LaserScan* out);

  const HokuyoParameters& parameters() const { return params_; }  // valid once connected
  const HokuyoStats& stats() const { return stats_; }
  uint32_t last_sensor_timestamp_ms() const { return sensor_ms_; }
  const std::string& last_error() const { return last_error_; }

 private:
  // Writes `command` (no LF) and returns the data lines of the reply whose echo is
  // `command`, skipping anything else (scan blocks of an old stream). Checks the status
  // against `ok_status` (a list of acceptable 2-char codes).
  std::vector<std::string> Exchange(const std::string& command,
                                    const std::vector<std::string>& ok_status,
                                    std::string* status = nullptr);
  // One reply block (lines, CR stripped, without the empty line), by `deadline`.
  std::vector<std::string> ReadBlock(std::chrono::steady_clock::time_point deadline,
                                     const std::string& what);
  void EnsureConnected();
  void Drop();  // close after a failure and start the retry interval
  void ConvertScan(const std::vector<uint32_t>& values, LaserScan* out) const;
  // A scan block -> `out` (false, and counted, when it is not a good scan).
  bool ParseScanBlock(const std::vector<std::string>& lines, LaserScan* out);
  bool BlockBuffered() const;

  HokuyoDriverOptions options_;
  SerialLine line_;
  bool ever_connected_ = false;
  HokuyoParameters params_;
  int start_ = 0, end_ = 0, cluster_ = 1;
  HokuyoStats stats_;
  uint32_t sensor_ms_ = 0;
  std::string last_error_;
};

}  // namespace lookout::devices
