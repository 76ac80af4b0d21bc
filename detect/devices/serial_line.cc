#include "detect/devices/serial_line.h"

#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <boost/asio/read_until.hpp>
#include <boost/asio/write.hpp>

#include <stdexcept>

namespace lookout::devices {

namespace asio = boost::asio;

void SerialLine::Open(const std::string& device, unsigned baud_rate) {
  Close();
  port_ = std::make_unique<asio::serial_port>(io_);
  boost::system::error_code ec;
  port_->open(device, ec);
  if (ec) {
    port_.reset();
    throw std::runtime_error("cannot open " + device + ": " + ec.message());
  }
  // Line settings: failures are ignored, a pseudo-terminal or a USB device takes what it
  // can and the protocol works either way.
  port_->set_option(asio::serial_port::baud_rate(baud_rate), ec);
  port_->set_option(asio::serial_port::character_size(8), ec);
  port_->set_option(asio::serial_port::parity(asio::serial_port::parity::none), ec);
  port_->set_option(asio::serial_port::stop_bits(asio::serial_port::stop_bits::one), ec);
  port_->set_option(asio::serial_port::flow_control(asio::serial_port::flow_control::none), ec);
  tcflush(port_->native_handle(), TCIOFLUSH);
  if (clock_) clock_->Discarded();
}

void SerialLine::Close() {
  if (port_) {
    boost::system::error_code ec;
    port_->close(ec);
    port_.reset();
  }
  buffer_.consume(buffer_.size());
}

void SerialLine::DiscardInput() {
  buffer_.consume(buffer_.size());
  if (is_open()) {
    tcflush(port_->native_handle(), TCIFLUSH);
    if (clock_) clock_->Discarded();
  }
}

size_t SerialLine::ReadAvailable() {
  const int fd = port_->native_handle();
  int n = 0;
  if (ioctl(fd, FIONREAD, &n) != 0 || n <= 0) return 0;
  auto space = buffer_.prepare(static_cast<size_t>(n));
  const ssize_t got = ::read(fd, space.data(), static_cast<size_t>(n));
  if (got <= 0) return 0;
  buffer_.commit(static_cast<size_t>(got));
  if (clock_) clock_->Received(static_cast<size_t>(got));
  return static_cast<size_t>(got);
}

bool SerialLine::Write(std::string_view bytes, std::string* error) {
  // Counted before the write: the device may read the bytes before write() returns, and
  // a clock that saw them taken before sent would wait for them (device_clock.h). A
  // failed write leaves the line to be reopened, which discards the count.
  if (clock_ && !bytes.empty()) clock_->Sent(bytes.size());
  boost::system::error_code ec;
  asio::write(*port_, asio::buffer(bytes.data(), bytes.size()), ec);
  if (ec && clock_) clock_->Discarded();  // the device is gone: nothing on its way will arrive
  if (ec && error) *error = ec.message();
  return !ec;
}

SerialLine::Wait SerialLine::ReadUntil(const std::string& delimiter, Clock::time_point deadline,
                                       std::string* error) {
  const auto left = deadline - Now();
  if (left <= Clock::duration::zero()) return Wait::kTimeout;
  bool done = false;
  boost::system::error_code read_ec;
  // The wait and what it took from the device as it comes, for a simulated clock
  // (device_clock.h).
  size_t reported = buffer_.size();
  const auto report = [&] {
    if (clock_ && buffer_.size() > reported) clock_->Received(buffer_.size() - reported);
    reported = buffer_.size();
  };
  if (clock_) clock_->Waiting(true);
  io_.restart();
  asio::async_read_until(*port_, buffer_, delimiter, [&](const boost::system::error_code& e, size_t) {
    read_ec = e;
    done = true;
  });
  // On a clock of its own (device_clock.h) the deadline is that clock's: wait again
  // until it has passed there (a simulated clock may run slower than it promised).
  for (auto wait = left; !done && wait > Clock::duration::zero(); wait = deadline - Now()) {
    io_.run_for(clock_ ? clock_->RealFor(wait) : wait);
    report();
  }
  const bool timed_out = !done;
  // Cancel and let the aborted handler run before its captures go out of scope. One
  // cancel is not enough: when the time ran out between two steps of the composed read
  // (a read finished, its continuation queued, no read pending), cancel() finds nothing,
  // and running the continuation starts a new read that a silent device never ends
  // (a hang seen in the soak and in HokuyoDriverTest). So: cancel, run one handler,
  // until the read is over.
  while (!done) {
    boost::system::error_code ec;
    port_->cancel(ec);
    io_.restart();
    io_.run_one();
  }
  report();
  if (clock_) clock_->Waiting(false);
  if (timed_out) return Wait::kTimeout;
  if (read_ec) {
    if (error) *error = read_ec.message();
    return Wait::kError;
  }
  return Wait::kReady;
}

bool SerialLine::MayRetry(std::chrono::milliseconds interval) const {
  return !attempted_ || Now() - last_attempt_ >= interval;
}

void SerialLine::MarkAttempt() {
  attempted_ = true;
  last_attempt_ = Now();
}

void SerialLine::RetryFrom(Clock::time_point t) {
  attempted_ = true;
  last_attempt_ = t;
}

void SerialLine::Fail() {
  // The retry interval counts from the failure.
  MarkAttempt();
  Close();
}

}  // namespace lookout::devices
