#include "detect/devices/emulation/hokuyo_emulator.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <limits>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <numbers>
#include <stdexcept>

#include "detect/devices/scip_protocol.h"

namespace lookout::devices {
namespace {

// Parses `s` as an unsigned decimal number of exactly its length; false otherwise.
bool Number(std::string_view s, int* out) {
  if (s.empty()) return false;
  int v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  *out = v;
  return true;
}

// Echo + status line + (data) + the empty line that ends a reply.
std::string Reply(const std::string& echo, const std::string& status, const std::string& data = "") {
  return echo + "\n" + ScipLine(status) + data + "\n";
}

}  // namespace

void HokuyoEmulatorOptions::Validate() const {
  auto bad = [](const std::string& field, const std::string& v, const char* why) {
    throw std::invalid_argument("Hokuyo emulator: " + field + " = " + v + " " + why);
  };
  if (steps_per_turn < 1 || steps_per_turn > 9999)
    bad("steps_per_turn", std::to_string(steps_per_turn), "must be 1..9999");
  if (min_step < 0 || min_step > max_step || max_step > 9999)
    bad("min_step/max_step", std::to_string(min_step) + "/" + std::to_string(max_step),
        "must satisfy 0 <= min_step <= max_step <= 9999");
  if (front_step < min_step || front_step > max_step)
    bad("front_step", std::to_string(front_step), "must lie within min_step..max_step");
  if (min_range_mm < 1 || min_range_mm >= max_range_mm)
    bad("min_range_mm", std::to_string(min_range_mm), "must be >= 1 and below max_range_mm");
  if (max_range_mm >= static_cast<int>(HokuyoEmulator::kNoReturnCode))
    bad("max_range_mm", std::to_string(max_range_mm), "must be below 65533 (the no-return code)");
  if (!(scan_rate_hz > 0 && scan_rate_hz <= 1000))
    bad("scan_rate_hz", std::to_string(scan_rate_hz), "must be in (0, 1000]");
  if (!(poll_interval_s > 0 && poll_interval_s <= 0.1))
    bad("poll_interval_s", std::to_string(poll_interval_s), "must be in (0, 0.1]");
  if (faults && link_path.empty() && faults->MayInject(FaultKind::kDisconnect, FaultDevice::kLaser))
    bad("link_path", "''", "must be set when the fault schedule disconnects the laser (the client finds the new terminal through it)");
  if (max_queued_bytes < 16 * 1024)
    bad("max_queued_bytes", std::to_string(max_queued_bytes), "must be >= 16384 (a few scans)");
}

HokuyoEmulator::HokuyoEmulator(const HokuyoEmulatorOptions& options)
    : options_(options), injector_(options.faults, FaultDevice::kLaser) {
  options_.Validate();
  t0_ = Now();
}

HokuyoEmulator::~HokuyoEmulator() { Stop(); }

double HokuyoEmulator::Now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string HokuyoEmulator::slave_path() const { return port_.slave_path(); }
bool HokuyoEmulator::laser_on() const {
  std::lock_guard lock(mu_);
  return laser_on_;
}
bool HokuyoEmulator::streaming() const {
  std::lock_guard lock(mu_);
  return md_active_;
}
long HokuyoEmulator::commands() const {
  std::lock_guard lock(mu_);
  return commands_;
}
long HokuyoEmulator::scans_sent() const {
  std::lock_guard lock(mu_);
  return scans_sent_;
}
long HokuyoEmulator::scans_dropped() const {
  std::lock_guard lock(mu_);
  return scans_dropped_;
}

void HokuyoEmulator::ResetLocked() {
  laser_on_ = false;
  md_active_ = false;
  line_.clear();
}

uint32_t HokuyoEmulator::StepValue(const LaserScan& scan, int step) const {
  if (scan.ranges.empty() || !(scan.angle_increment != 0)) return kErrorCode;
  const double bearing = (step - options_.front_step) * 2.0 * std::numbers::pi / options_.steps_per_turn;
  const double fi = std::round((bearing - scan.start_angle) / scan.angle_increment);
  if (!(fi >= 0 && fi < static_cast<double>(scan.ranges.size()))) return kErrorCode;
  const size_t i = static_cast<size_t>(fi);
  switch (scan.Kind(i)) {
    case BeamKind::kInvalid: return kErrorCode;
    case BeamKind::kNoReturn: return kNoReturnCode;
    case BeamKind::kHit: break;
  }
  const double mm = std::round(static_cast<double>(scan.ranges[i]) * 1000.0);
  if (mm < options_.min_range_mm) return kErrorCode;
  if (mm > options_.max_range_mm) return kNoReturnCode;
  return static_cast<uint32_t>(mm);
}

bool HokuyoEmulator::ScanLocked(double now, int start, int end, int cluster,
                                std::vector<uint32_t>* values) {
  values->clear();
  if (exhausted_) return false;
  if (options_.source) {
    scan_ = LaserScan{};
    if (!options_.source(now, &scan_)) {
      exhausted_ = true;
      return false;
    }
  }
  const int c = std::max(cluster, 1);
  const auto dmin = static_cast<uint32_t>(options_.min_range_mm);
  const auto dmax = static_cast<uint32_t>(options_.max_range_mm);
  for (int s = start; s <= end; s += c) {
    uint32_t best = 0;
    bool valid = false;
    uint32_t first = 0;
    for (int k = s; k < std::min(s + c, end + 1); ++k) {
      const uint32_t v = options_.source ? StepValue(scan_, k) : 1000u + static_cast<uint32_t>(k);
      if (k == s) first = v;
      if (v >= dmin && v <= dmax && (!valid || v < best)) {
        best = v;
        valid = true;
      }
    }
    values->push_back(valid ? best : first);
  }
  ++scans_sent_;
  return true;
}

std::string HokuyoEmulator::ScanDataLocked(double now, const std::vector<uint32_t>& values) {
  const double ms = std::max(0.0, (now - t0_) * 1000.0);
  const auto stamp = static_cast<uint32_t>(static_cast<uint64_t>(std::llround(ms)) & 0xFFFFFF);
  std::string data = FormatScipScanData(stamp, values);
  const int every = fault_corrupt_ ? 1 : corrupt_every_.load();
  if (every <= 0) {
    data_lines_ += static_cast<long>((values.size() * 3 + kScipLineChars - 1) / kScipLineChars);
    return data;
  }
  // Corrupt the sum (the character before each LF) of every n-th data line, skipping the
  // timestamp line so that a corrupted scan is always a data checksum error.
  size_t begin = data.find('\n') + 1;
  while (begin < data.size()) {
    const size_t nl = data.find('\n', begin);
    if (++data_lines_ % every == 0) {
      char& sum = data[nl - 1];
      sum = sum == 0x6F ? 0x30 : static_cast<char>(sum + 1);
    }
    begin = nl + 1;
  }
  return data;
}

std::string HokuyoEmulator::ExecuteLocked(const std::string& line) {
  ++commands_;
  const double now = Now();
  const size_t semi = line.find(';');
  const std::string cmd = line.substr(0, semi);
  auto ok = [&](const std::string& data = "") { return Reply(line, "00", data); };

  if (cmd == "SCIP2.0") return ok();  // already in SCIP 2.0; the real unit may say "0E"
  if (cmd == "VV")
    return ok(FormatScipInfoLine("VEND", "Hokuyo Automatic Co.,Ltd.") +
              FormatScipInfoLine("PROD", "SOKUIKI Sensor TOP-URG UTM-30LX") +
              FormatScipInfoLine("FIRM", "1.20.00 (lookout emulator)") +
              FormatScipInfoLine("PROT", "SCIP 2.0") +
              FormatScipInfoLine("SERI", options_.serial));
  if (cmd == "PP") {
    const int rpm = static_cast<int>(std::lround(options_.scan_rate_hz * 60.0));
    return ok(FormatScipInfoLine("MODL", "UTM-30LX") +
              FormatScipInfoLine("DMIN", std::to_string(options_.min_range_mm)) +
              FormatScipInfoLine("DMAX", std::to_string(options_.max_range_mm)) +
              FormatScipInfoLine("ARES", std::to_string(options_.steps_per_turn)) +
              FormatScipInfoLine("AMIN", std::to_string(options_.min_step)) +
              FormatScipInfoLine("AMAX", std::to_string(options_.max_step)) +
              FormatScipInfoLine("AFRT", std::to_string(options_.front_step)) +
              FormatScipInfoLine("SCAN", std::to_string(rpm)));
  }
  if (cmd == "II") {
    const auto ms = static_cast<uint32_t>(
        static_cast<uint64_t>(std::llround(std::max(0.0, now - t0_) * 1000.0)) & 0xFFFFFF);
    return ok(FormatScipInfoLine("MODL", "UTM-30LX") +
              FormatScipInfoLine("LASR", laser_on_ ? "ON" : "OFF") +
              FormatScipInfoLine("SCSP", "Initial(2400[rpm])") +
              FormatScipInfoLine("MESM", "Measuring by Normal Mode") +
              FormatScipInfoLine("SBPS", "USB only") +
              FormatScipInfoLine("TIME", ScipEncode(ms, 4)) +
              FormatScipInfoLine("STAT", "Sensor works well."));
  }
  if (cmd == "BM") {
    if (laser_on_) return Reply(line, "02");
    laser_on_ = true;
    return ok();
  }
  if (cmd == "QT") {
    laser_on_ = false;
    md_active_ = false;
    return ok();
  }
  if (cmd == "RS") {
    laser_on_ = false;
    md_active_ = false;
    return ok();
  }
  const bool gd = cmd.rfind("GD", 0) == 0, md = cmd.rfind("MD", 0) == 0;
  if (!gd && !md) return Reply(line, "0E");

  // GD/MD parameters, checked in the order of the specification's status codes.
  int start = 0, end = 0, cluster = 0, interval = 0, scans = 0;
  const std::string_view p(cmd);
  if (p.size() < 6 || !Number(p.substr(2, 4), &start)) return Reply(line, "01");
  if (p.size() < 10 || !Number(p.substr(6, 4), &end)) return Reply(line, "02");
  if (p.size() < 12 || !Number(p.substr(10, 2), &cluster)) return Reply(line, "03");
  if (start < options_.min_step || end > options_.max_step) return Reply(line, "04");
  if (end < start) return Reply(line, "05");
  if (md) {
    if (p.size() < 13 || !Number(p.substr(12, 1), &interval)) return Reply(line, "06");
    if (p.size() != 15 || !Number(p.substr(13, 2), &scans)) return Reply(line, "07");
  } else if (p.size() != 12) {
    return Reply(line, "03");
  }

  if (gd) {
    if (!laser_on_) return Reply(line, "10");
    std::vector<uint32_t> values;
    if (!ScanLocked(now, start, end, cluster, &values)) return Reply(line, "50");
    return ok(ScanDataLocked(now, values));
  }
  // MD: laser on, acknowledge, then stream from Poll(); the first scan is due at once.
  laser_on_ = true;
  md_active_ = true;
  md_start_ = start;
  md_end_ = end;
  md_cluster_ = cluster;
  md_interval_ = interval;
  md_remaining_ = scans == 0 ? -1 : scans;
  md_echo_ = line;
  next_scan_ = now;
  return ok();
}

std::string HokuyoEmulator::Feed(std::string_view bytes) {
  std::lock_guard lock(mu_);
  std::string out;
  if (silent_ || fault_silent_) {
    line_.clear();
    return out;
  }
  for (char c : bytes) {
    if (c == '\n' || c == '\r') {
      // CR, LF and CR LF all end a command; the empty line between CR and LF is ignored.
      if (!line_.empty()) out += ExecuteLocked(line_);
      line_.clear();
      continue;
    }
    // A command is at most 15 characters + ";" + 16; longer input is noise.
    if (line_.size() < 64) line_ += c;
  }
  return out;
}

std::string HokuyoEmulator::Poll() {
  std::lock_guard lock(mu_);
  if (silent_ || fault_silent_ || !md_active_) return "";
  const double now = Now();
  if (now < next_scan_) return "";
  const double period = (md_interval_ + 1) / options_.scan_rate_hz;
  // Keep the sensor's rhythm, but after a stall (or a jumping clock) skip the missed
  // scans instead of sending a burst.
  next_scan_ += period;
  if (next_scan_ <= now) next_scan_ = now + period;
  std::vector<uint32_t> values;
  if (!ScanLocked(now, md_start_, md_end_, md_cluster_, &values)) return "";
  std::string echo = md_echo_;
  if (md_remaining_ > 0) {
    --md_remaining_;
    echo[13] = static_cast<char>('0' + md_remaining_ / 10);
    echo[14] = static_cast<char>('0' + md_remaining_ % 10);
    if (md_remaining_ == 0) md_active_ = false;
  }
  return Reply(echo, "99", ScanDataLocked(now, values));
}

double HokuyoEmulator::NextScanDue() const {
  std::lock_guard lock(mu_);
  if (silent_ || fault_silent_ || !md_active_) return std::numeric_limits<double>::infinity();
  return next_scan_;
}

void HokuyoEmulator::Start() {
  port_.Start(
      [this] {
        ResetLocked();  // a power cycle
        exhausted_ = false;
        t0_ = Now();
      },
      [this] { Run(); });
}

void HokuyoEmulator::Stop() { port_.Stop(); }

void HokuyoEmulator::Run() {
  char buf[512];
  std::string queued;  // bytes not yet accepted by the terminal
  // Queues bytes for the terminal / drops those not sent, telling options_.sending.
  const auto queue = [&](std::string bytes) {
    if (options_.sending && !bytes.empty()) options_.sending(static_cast<std::ptrdiff_t>(bytes.size()));
    queued += bytes;
  };
  const auto drop_queued = [&] {
    if (options_.sending && !queued.empty()) options_.sending(-static_cast<std::ptrdiff_t>(queued.size()));
    queued.clear();
  };
  const timespec wait{0, static_cast<long>(options_.poll_interval_s * 1e9)};
  while (!port_.stopping()) {
    const double now = Now();
    const Fault* fault = injector_.Update(now);
    const FaultKind kind = fault ? fault->kind : FaultKind::kSilence;
    fault_silent_ = fault && kind == FaultKind::kSilence;
    fault_corrupt_ = fault && kind == FaultKind::kChecksum;
    if (fault && kind == FaultKind::kDisconnect) {
      // Unplugged: the terminal goes away (the client's reads fail) until the fault ends.
      port_.Unplug([&] {
        ResetLocked();
        drop_queued();
        if (options_.unplugged) options_.unplugged();
        injector_.Clear();
      });
      if (options_.next_event) options_.next_event(std::numeric_limits<double>::infinity());
      nanosleep(&wait, nullptr);
      continue;
    }
    // Plugged in again: a new terminal behind the same link (retried until it opens).
    if (port_.master_fd() < 0 && !port_.Replug([this] { ResetLocked(); })) {
      nanosleep(&wait, nullptr);
      continue;
    }
    const int fd = port_.master_fd();
    pollfd p{fd, static_cast<short>(POLLIN | (queued.empty() ? 0 : POLLOUT)), 0};
    const int r = ppoll(&p, 1, &wait, nullptr);
    if (r > 0 && (p.revents & POLLIN)) {
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n > 0) {
        queue(injector_.Outgoing(now, Feed(std::string_view(buf, static_cast<size_t>(n)))));
        if (options_.consumed) options_.consumed(static_cast<size_t>(n));
      }
    }
    std::string scan = Poll();
    if (!scan.empty()) {
      if (queued.size() + scan.size() > options_.max_queued_bytes) {
        std::lock_guard lock(mu_);
        ++scans_dropped_;
      } else {
        queue(injector_.Outgoing(now, std::move(scan)));
      }
    }
    queue(injector_.Due(now));
    if (silent_ || fault_silent_) drop_queued();
    if (options_.next_event) options_.next_event(NextScanDue());
    if (!queued.empty()) {
      const ssize_t w = write(fd, queued.data(), queued.size());
      if (w > 0) queued.erase(0, static_cast<size_t>(w));
    }
  }
}

}  // namespace lookout::devices
