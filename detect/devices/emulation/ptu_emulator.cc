#include "detect/devices/emulation/ptu_emulator.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <sstream>
#include <stdexcept>


namespace lookout::devices {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << std::llround(v);
  return s.str();
}

// Parses the integer argument after a command's letters; false when it is not one.
bool ParseArg(const std::string& s, long* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *out = std::strtol(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}

}  // namespace

void PtuEmulatorOptions::Validate() const {
  if (!(resolution_arcsec > 0))
    throw std::invalid_argument("PTU emulator: resolution_arcsec = " +
                                std::to_string(resolution_arcsec) + " must be > 0");
  pan.Validate();
  tilt.Validate();
  if (!(poll_interval_s > 0 && poll_interval_s <= 0.1))
    throw std::invalid_argument("PTU emulator: poll_interval_s = " + std::to_string(poll_interval_s) +
                                " must be in (0, 0.1]");
  if (faults && link_path.empty() && faults->MayInject(FaultKind::kDisconnect, FaultDevice::kPtu))
    throw std::invalid_argument(
        "PTU emulator: link_path = '' must be set when the fault schedule disconnects the PTU "
        "(the client finds the new terminal through it)");
}

PtuEmulator::PtuEmulator(const PtuEmulatorOptions& options)
    : options_(options), pan_(options.pan), tilt_(options.tilt),
      echo_(options.echo), verbose_(options.verbose), injector_(options.faults, FaultDevice::kPtu) {
  options_.Validate();
}

PtuEmulator::~PtuEmulator() { Stop(); }

double PtuEmulator::Now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void PtuEmulator::AdvanceLocked(double now) {
  if (last_time_ >= 0 && now > last_time_) {
    pan_.Advance(now - last_time_);
    tilt_.Advance(now - last_time_);
  }
  if (now > last_time_) last_time_ = now;
}

std::string PtuEmulator::slave_path() const { return port_.slave_path(); }
double PtuEmulator::pan_steps() const {
  std::lock_guard lock(mu_);
  return pan_.position();
}
double PtuEmulator::tilt_steps() const {
  std::lock_guard lock(mu_);
  return tilt_.position();
}
double PtuEmulator::pan_target_steps() const {
  std::lock_guard lock(mu_);
  return pan_.target();
}
long PtuEmulator::commands() const {
  std::lock_guard lock(mu_);
  return commands_;
}

std::string PtuEmulator::ExecuteLocked(const std::string& raw) {
  ++commands_;
  std::string t;
  for (char c : raw) t += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  auto ok = [](const std::string& value = "") {
    return value.empty() ? std::string("*\r\n") : "* " + value + "\r\n";
  };
  auto err = [](const std::string& msg) { return "! " + msg + "\r\n"; };
  auto query = [&](const std::string& words, double v) {
    return ok(verbose_ ? words + " " + Num(v) : Num(v));
  };

  // Single-letter and fixed commands first.
  if (t == "E") return ok(echo_ ? "Echoing ON" : "Echoing OFF");
  if (t == "EE") { echo_ = true; return ok(); }
  if (t == "ED") { echo_ = false; return ok(); }
  if (t == "F") return ok(verbose_ ? "ASCII verbose mode" : "ASCII terse mode");
  if (t == "FV") { verbose_ = true; return ok(); }
  if (t == "FT") { verbose_ = false; return ok(); }
  if (t == "I") { slaved_ = false; return ok(); }
  if (t == "S") { slaved_ = true; return ok(); }
  if (t == "H") { pan_.Halt(); tilt_.Halt(); return ok(); }
  if (t == "R") { pan_.SetTarget(0); tilt_.SetTarget(0); return ok(); }
  if (t == "V") return ok("Pan-Tilt Controller emulator (lookout), PTU-D46 protocol");
  if (t == "A") {
    if (pending_pan_set_) pan_.SetTarget(pending_pan_);
    if (pending_tilt_set_) tilt_.SetTarget(pending_tilt_);
    pending_pan_set_ = pending_tilt_set_ = false;
    awaiting_ = true;  // answered by DrainLocked once both axes stop
    return "";
  }
  if (t.size() < 2 || (t[0] != 'P' && t[0] != 'T')) return err("Illegal Command");

  const bool is_pan = t[0] == 'P';
  PtuMotionModel& axis = is_pan ? pan_ : tilt_;
  const char* name = is_pan ? "Pan" : "Tilt";
  const char op = t[1];
  const std::string arg = t.substr(2);
  long v = 0;
  const bool has_arg = !arg.empty();
  if (has_arg && !ParseArg(arg, &v)) return err("Illegal argument");

  switch (op) {
    case 'P':
    case 'O': {
      if (!has_arg) {
        if (op == 'O') return err("Illegal Command");
        return query(std::string("Current ") + name + " position is", axis.position());
      }
      const double base = op == 'O' ? (slaved_ && (is_pan ? pending_pan_set_ : pending_tilt_set_)
                                           ? (is_pan ? pending_pan_ : pending_tilt_)
                                           : axis.target())
                                    : 0.0;
      const double target = base + v;
      if (target > axis.options().max_steps)
        return err(std::string("Maximum allowable ") + name + " position exceeded");
      if (target < axis.options().min_steps)
        return err(std::string("Minimum allowable ") + name + " position exceeded");
      if (slaved_) {
        (is_pan ? pending_pan_ : pending_tilt_) = target;
        (is_pan ? pending_pan_set_ : pending_tilt_set_) = true;
      } else {
        axis.SetTarget(target);
      }
      return ok();
    }
    case 'S':
      if (!has_arg) return query(std::string("Target ") + name + " speed is", axis.options().speed);
      if (v <= 0) return err(std::string("Illegal ") + name + " speed");
      axis.SetSpeed(v);
      return ok();
    case 'A':
      if (!has_arg)
        return query(std::string(name) + " acceleration is", axis.options().acceleration);
      if (v <= 0) return err(std::string("Illegal ") + name + " acceleration");
      axis.SetAcceleration(v);
      return ok();
    case 'B':
      if (!has_arg)
        return query(std::string("Current ") + name + " base speed is", axis.options().base_speed);
      if (v < 0 || v > axis.options().speed) return err(std::string("Illegal ") + name + " base speed");
      axis.SetBaseSpeed(v);
      return ok();
    case 'N':
      if (has_arg) return err("Illegal Command");
      return query(std::string("Minimum ") + name + " position is", axis.options().min_steps);
    case 'X':
      if (has_arg) return err("Illegal Command");
      return query(std::string("Maximum ") + name + " position is", axis.options().max_steps);
    case 'R': {
      if (has_arg) return err("Illegal Command");
      std::ostringstream s;
      s.precision(7);
      s << options_.resolution_arcsec;
      return ok(verbose_ ? std::string(name) + " resolution is " + s.str() +
                               " seconds arc per position"
                         : s.str());
    }
    case 'D':  // current speed, steps/s
      if (has_arg) return err("Illegal Command");
      return query(std::string("Current ") + name + " speed is", axis.velocity());
    default:
      return err("Illegal Command");
  }
}

std::string PtuEmulator::DrainLocked() {
  std::string out;
  if (awaiting_ && !pan_.moving() && !tilt_.moving()) {
    awaiting_ = false;
    out += "*\r\n";
    while (!awaiting_ && !queued_.empty()) {
      const std::string t = queued_.front();
      queued_.pop_front();
      out += ExecuteLocked(t);
    }
  }
  return out;
}

std::string PtuEmulator::Feed(std::string_view bytes) {
  std::lock_guard lock(mu_);
  AdvanceLocked(Now());
  std::string out;
  if (silent_ || fault_silent_) {
    token_.clear();
    return out;
  }
  for (char c : bytes) {
    const bool delim = c == ' ' || c == '\r' || c == '\n';
    if (echo_ && c != '\r' && c != '\n') out += c;
    if (!delim) {
      if (token_.size() < 64) token_ += c;
      continue;
    }
    if (token_.empty()) continue;
    if (awaiting_) {
      queued_.push_back(token_);
    } else {
      out += ExecuteLocked(token_);
    }
    token_.clear();
  }
  out += DrainLocked();
  return out;
}

std::string PtuEmulator::Poll() {
  std::lock_guard lock(mu_);
  AdvanceLocked(Now());
  if (silent_ || fault_silent_) return "";
  return DrainLocked();
}

void PtuEmulator::Start() {
  port_.Start([this] { last_time_ = -1; }, [this] { Run(); });
}

void PtuEmulator::Stop() { port_.Stop(); }

void PtuEmulator::Run() {
  char buf[512];
  const timespec wait{0, static_cast<long>(options_.poll_interval_s * 1e9)};
  while (!port_.stopping()) {
    const double now = Now();
    const Fault* fault = injector_.Update(now);
    fault_silent_ = fault && fault->kind == FaultKind::kSilence;
    if (fault && fault->kind == FaultKind::kDisconnect) {
      // Unplugged: the terminal goes away (the client's reads fail) until the fault ends.
      port_.Unplug([this] {
        if (options_.unplugged) options_.unplugged();
        token_.clear();
        queued_.clear();
        awaiting_ = false;
        injector_.Clear();
      });
      nanosleep(&wait, nullptr);
      continue;
    }
    // Plugged in again: a new terminal behind the same link, the controller's serial
    // settings back at their power-up defaults (retried until it opens).
    if (port_.master_fd() < 0 && !port_.Replug([this] {
          echo_ = options_.echo;
          verbose_ = options_.verbose;
        })) {
      nanosleep(&wait, nullptr);
      continue;
    }
    const int fd = port_.master_fd();
    pollfd p{fd, POLLIN, 0};
    const int r = ppoll(&p, 1, &wait, nullptr);
    std::string out;
    ssize_t n = 0;
    if (r > 0 && (p.revents & POLLIN)) {
      n = read(fd, buf, sizeof buf);
      if (n > 0) out = Feed(std::string_view(buf, static_cast<size_t>(n)));
    }
    out += Poll();
    out = injector_.Outgoing(now, std::move(out));
    out += injector_.Due(now);
    if (!out.empty()) {
      // Non-blocking: with no reader the output is dropped, as a real unit's would be lost.
      const auto size = static_cast<std::ptrdiff_t>(out.size());
      if (options_.sending) options_.sending(size);
      const ssize_t w = write(fd, out.data(), out.size());
      const std::ptrdiff_t lost = size - std::max<std::ptrdiff_t>(w, 0);
      if (lost > 0 && options_.sending) options_.sending(-lost);
    }
    if (n > 0 && options_.consumed) options_.consumed(static_cast<size_t>(n));
  }
}

}  // namespace lookout::devices
