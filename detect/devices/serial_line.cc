#include "detect/devices/serial_line.h"

#include <termios.h>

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
  if (is_open()) tcflush(port_->native_handle(), TCIFLUSH);
}

bool SerialLine::Write(std::string_view bytes, std::string* error) {
  boost::system::error_code ec;
  asio::write(*port_, asio::buffer(bytes.data(), bytes.size()), ec);
  if (ec && error) *error = ec.message();
  return !ec;
}

SerialLine::Wait SerialLine::ReadUntil(const std::string& delimiter, Clock::time_point deadline,
                                       std::string* error) {
  const auto left = deadline - Now();
  if (left <= Clock::duration::zero()) return Wait::kTimeout;
  bool done = false;
  boost::system::error_code read_ec;
  io_.restart();
  asio::async_read_until(*port_, buffer_, delimiter, [&](const boost::system::error_code& e, size_t) {
    read_ec = e;
    done = true;
  });
  // On a clock of its own (device_clock.h) the deadline is that clock's: wait again
  // until it has passed there (a simulated clock may run slower than it promised).
  for (auto wait = left; !done && wait > Clock::duration::zero(); wait = deadline - Now())
    io_.run_for(clock_ ? clock_->RealFor(wait) : wait);
  if (!done) {
    // Cancel and let the aborted handler run before its captures go out of scope.
    boost::system::error_code ec;
    port_->cancel(ec);
    io_.restart();
    io_.run();
    return Wait::kTimeout;
  }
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
