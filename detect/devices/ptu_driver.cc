#include "detect/devices/ptu_driver.h"

#include <boost/asio/buffers_iterator.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>

#include "detect/devices/ptu_protocol.h"

namespace lookout::devices {

namespace asio = boost::asio;

void PtuDriverOptions::Validate() const {
  auto bad = [](const std::string& field, const std::string& v, const char* why) {
    throw std::invalid_argument("PTU driver: " + field + " = " + v + " " + why);
  };
  if (device.empty()) bad("device", "''", "must name a serial device");
  if (baud_rate == 0) bad("baud_rate", "0", "must be > 0");
  if (timeout_ms < 1) bad("timeout_ms", std::to_string(timeout_ms), "must be >= 1");
  if (reconnect_interval_ms < 0)
    bad("reconnect_interval_ms", std::to_string(reconnect_interval_ms), "must be >= 0");
  if (!(resolution_arcsec > 0))
    bad("resolution_arcsec", std::to_string(resolution_arcsec), "must be > 0");
  if (pan_direction != 1 && pan_direction != -1)
    bad("pan_direction", std::to_string(pan_direction), "must be 1 or -1");
  if (pan_min_steps > 0 || pan_max_steps < 0)
    bad("pan_min_steps/pan_max_steps",
        std::to_string(pan_min_steps) + "/" + std::to_string(pan_max_steps),
        "must bracket 0");
}

PtuDriver::PtuDriver(const PtuDriverOptions& options)
    : options_(options),
      pan_min_(options.pan_min_steps),
      pan_max_(options.pan_max_steps),
      speed_steps_(options.pan_speed_steps),
      accel_steps_(options.pan_acceleration_steps) {
  options_.Validate();
  line_.set_clock(options_.clock);
}

PtuDriver::~PtuDriver() { Close(); }

bool PtuDriver::connected() const { return line_.is_open() && handshake_steps_done_ < 0; }

void PtuDriver::Drop(SerialLine::Clock::time_point asked) {
  line_.Fail();
  // The unit was last asked at `asked`: one that came back since then is tried one interval
  // after it, so it is in use again within an interval of its return. Still at most one
  // timeout per interval, as long as the timeout is the shorter.
  if (options_.timeout_ms < options_.reconnect_interval_ms) line_.RetryFrom(asked);
}

void PtuDriver::Close() { line_.Close(); }

void PtuDriver::Connect() {
  if (connected()) return;
  if (!line_.is_open()) {
    // The only place the handshake restarts: while the line is closed the count is never
    // read (connected() asks for an open line first).
    handshake_steps_done_ = 0;
    attempt_start_ = line_.Now();
    try {
      line_.Open(options_.device, options_.baud_rate);
    } catch (const std::runtime_error& e) {
      throw PtuTimeout(std::string("PTU: ") + e.what());
    }
  }
  // The handshake, one exchange per step, so that one cut short by a cycle's time can go on
  // where it stopped. Echo off and terse replies make parsing unambiguous; the parser copes
  // with both anyway, because the first command is sent while the unit may still echo.
  // PB comes after PS: the unit rejects a base speed above the speed.
  const auto limit = [&](const char* command, long* into) {
    const auto v = PtuReplyValue(ExchangeOnce(command, options_.timeout_ms));
    if (!v) throw PtuError("PTU: unreadable pan limit (" + std::string(command) + ") from " + options_.device);
    *into = std::lround(*v);
  };
  const auto set = [&](const char* command, double value) {
    if (value > 0) ExchangeOnce(command + std::to_string(std::lround(value)), options_.timeout_ms);
  };
  const std::function<void()> steps[] = {
      [&] { ExchangeOnce("ED", options_.timeout_ms); },
      [&] { ExchangeOnce("FT", options_.timeout_ms); },
      [&] { if (options_.query_limits) limit("PN", &pan_min_); },
      [&] { if (options_.query_limits) limit("PX", &pan_max_); },
      [&] { set("PS", speed_steps_); },
      [&] { set("PA", accel_steps_); },
      [&] { set("PB", options_.pan_base_speed_steps); },
  };
  try {
    for (; handshake_steps_done_ < static_cast<int>(std::size(steps)); ++handshake_steps_done_)
      steps[handshake_steps_done_]();
  } catch (const PtuBudgetSkip&) {
    throw;  // the line and the steps done are kept: the next call goes on from here
  } catch (...) {
    Close();
    throw;
  }
  handshake_steps_done_ = -1;  // complete
  ever_connected_ = true;
}

void PtuDriver::EnsureConnected() {
  if (connected()) return;
  // A handshake cut short by a cycle's time goes on at once; a closed line waits for the
  // retry interval.
  const bool resuming = line_.is_open();
  if (!resuming) {
    if (!line_.MayRetry(std::chrono::milliseconds(options_.reconnect_interval_ms)))
      throw PtuTimeout("PTU: " + options_.device + " not connected (waiting to reconnect)");
    line_.MarkAttempt();
  }
  const bool again = ever_connected_;
  try {
    Connect();
  } catch (const PtuBudgetSkip&) {
    throw;
  } catch (...) {
    // A failed reconnect counts the interval from its start, so that a unit that came
    // back while the attempt waited out its timeout is tried again one interval after the
    // last try (not one interval plus one timeout). Still at most one timeout per
    // interval, since the timeout is shorter; when it is not, from the failure.
    if (options_.timeout_ms < options_.reconnect_interval_ms) line_.RetryFrom(attempt_start_);
    throw;
  }
  if (again) ++reconnects_;
}

void PtuDriver::BeginCycle() {
  cycle_deadline_ = line_.Now() + std::chrono::milliseconds(options_.timeout_ms);
}

void PtuDriver::EndCycle() { cycle_deadline_.reset(); }

std::string PtuDriver::ExchangeOnce(const std::string& command, int timeout_ms) {
  const auto now = line_.Now();
  auto deadline = now + std::chrono::milliseconds(timeout_ms);
  if (cycle_deadline_) {
    // Half the timeout: a call started with less would most likely be cut short, and a
    // cut-short exchange costs a reconnect; skipped, it is simply retried next cycle.
    if (*cycle_deadline_ - now < std::chrono::microseconds(options_.timeout_ms * 500L)) {
      ++budget_skips_;
      throw PtuBudgetSkip("PTU: '" + command + "' not sent: this cycle's " + std::to_string(options_.timeout_ms) +
                       " ms are spent");
    }
    deadline = std::min(deadline, *cycle_deadline_);
  }
  // A reply that arrived after an earlier timeout must not answer this command.
  line_.DiscardInput();
  std::string error;
  if (!line_.Write(command + " ", &error)) {
    Drop(line_.Now());
    throw PtuTimeout("PTU: write to " + options_.device + " failed: " + error);
  }
  for (;;) {
    // A complete line already buffered?
    const auto data = line_.buffer().data();
    const std::string pending(asio::buffers_begin(data), asio::buffers_end(data));
    const size_t nl = pending.find('\n');
    if (nl != std::string::npos) {
      line_.buffer().consume(nl + 1);
      const auto reply = ParsePtuReply(std::string_view(pending).substr(0, nl));
      if (!reply) continue;  // an echo-only or empty line
      if (!reply->ok) throw PtuError("PTU: '" + command + "': " + reply->text);
      return reply->text;
    }
    const SerialLine::Wait w = line_.ReadUntil("\n", deadline, &error);
    if (w == SerialLine::Wait::kTimeout) {
      ++timeouts_;
      Drop(now);
      throw PtuTimeout("PTU: no reply to '" + command + "' from " + options_.device +
                       " within " + std::to_string(timeout_ms) + " ms" +
                       (cycle_deadline_ && deadline == *cycle_deadline_ ? " (the cycle's time)" : ""));
    }
    if (w == SerialLine::Wait::kError) {
      Drop(line_.Now());
      throw PtuTimeout("PTU: read from " + options_.device + " failed: " + error);
    }
  }
}

std::string PtuDriver::Exchange(const std::string& command) {
  EnsureConnected();
  return ExchangeOnce(command, options_.timeout_ms);
}

namespace {
long ValueOf(const std::string& text, const std::string& command) {
  const auto v = PtuReplyValue(text);
  if (!v) throw PtuError("PTU: '" + command + "': reply '" + text + "' is not a number");
  return std::lround(*v);
}
}  // namespace

void PtuDriver::SetPanSteps(long steps) { Exchange("PP" + std::to_string(steps)); }
long PtuDriver::PanSteps() { return ValueOf(Exchange("PP"), "PP"); }
void PtuDriver::SetTiltSteps(long steps) { Exchange("TP" + std::to_string(steps)); }
long PtuDriver::TiltSteps() { return ValueOf(Exchange("TP"), "TP"); }
void PtuDriver::SetPanSpeed(long v) {
  Exchange("PS" + std::to_string(v));
  speed_steps_ = static_cast<double>(v);
}
long PtuDriver::PanSpeed() { return ValueOf(Exchange("PS"), "PS"); }
void PtuDriver::SetPanAcceleration(long a) {
  Exchange("PA" + std::to_string(a));
  accel_steps_ = static_cast<double>(a);
}
void PtuDriver::Halt() { Exchange("H"); }
void PtuDriver::Await(int timeout_ms) {
  EnsureConnected();
  ExchangeOnce("A", timeout_ms);
}

double PtuDriver::StepsToRadians(double steps) const {
  return options_.pan_direction * PtuStepsToRadians(steps, options_.resolution_arcsec);
}
long PtuDriver::RadiansToSteps(double rad) const {
  return std::lround(options_.pan_direction *
                     PtuRadiansToSteps(rad, options_.resolution_arcsec));
}

bool PtuDriver::CommandPan(double pan_rad) {
  try {
    SetPanSteps(std::clamp(RadiansToSteps(pan_rad), pan_min_, pan_max_));
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::optional<double> PtuDriver::ReadPan() {
  try {
    return StepsToRadians(static_cast<double>(PanSteps()));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

double PtuDriver::pan_speed_rad_s() const {
  return PtuStepsToRadians(speed_steps_, options_.resolution_arcsec);
}
double PtuDriver::pan_base_speed_rad_s() const {
  return PtuStepsToRadians(std::min(options_.pan_base_speed_steps, speed_steps_),
                           options_.resolution_arcsec);
}
double PtuDriver::pan_acceleration_rad_s2() const {
  return PtuStepsToRadians(accel_steps_, options_.resolution_arcsec);
}

}  // namespace lookout::devices
