// A serial device as the project's instrument drivers use it (PtuDriver, HokuyoDriver):
// opened 8N1 without flow control (a USB CDC device and a pseudo-terminal accept and
// ignore the speed), read with a deadline (an asynchronous read run for the time left,
// then cancelled, Boost.Asio), and a retry gate: after a failure the line may be reopened
// only once the retry interval has passed, so that a dead instrument costs its caller at
// most one timeout per interval however long each timeout is.
//
// The drivers keep their own error types: this class reports, it does not throw, except
// Open.
//
// Thread safety: none; one thread uses a line.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/streambuf.hpp>

#include <chrono>
#include <memory>
#include <string>
#include <string_view>

#include "detect/devices/device_clock.h"

namespace lookout::devices {

class SerialLine {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Wait { kReady, kTimeout, kError };

  // The clock of deadlines and the retry gate (null: steady_clock), see device_clock.h.
  void set_clock(std::shared_ptr<const DeviceClock> clock) { clock_ = std::move(clock); }
  Clock::time_point Now() const { return clock_ ? clock_->Now() : Clock::now(); }

  // Opens `device` (closing an open one) and drops anything pending in both directions.
  // Throws std::runtime_error "cannot open DEVICE: why".
  void Open(const std::string& device, unsigned baud_rate);
  void Close();  // also empties buffer()
  bool is_open() const { return port_ && port_->is_open(); }

  // Drops what was received and not read yet (buffered here or by the OS): a reply that
  // came after an earlier timeout must not answer the next command.
  void DiscardInput();
  // Writes all of `bytes`; false with *error on failure.
  bool Write(std::string_view bytes, std::string* error);
  // Waits until buffer() holds `delimiter` or `deadline` passes. kError: *error says why.
  Wait ReadUntil(const std::string& delimiter, Clock::time_point deadline, std::string* error);
  // Appends to buffer() what the OS holds for this line now (never waits); returns the
  // bytes read. Requires is_open().
  size_t ReadAvailable();
  boost::asio::streambuf& buffer() { return buffer_; }
  const boost::asio::streambuf& buffer() const { return buffer_; }
  int native_handle() { return port_->native_handle(); }  // requires is_open()

  // The retry gate. MayRetry: no attempt yet, or the last attempt (or failure) is at least
  // `interval` ago. MarkAttempt records an attempt now; Fail records one and closes.
  bool MayRetry(std::chrono::milliseconds interval) const;
  void MarkAttempt();
  void Fail();
  // Makes the last attempt `t` (e.g. the start of a connect that failed later).
  void RetryFrom(Clock::time_point t);

 private:
  boost::asio::io_context io_;
  std::unique_ptr<boost::asio::serial_port> port_;
  boost::asio::streambuf buffer_;
  std::shared_ptr<const DeviceClock> clock_;
  bool attempted_ = false;
  Clock::time_point last_attempt_{};
};

}  // namespace lookout::devices
