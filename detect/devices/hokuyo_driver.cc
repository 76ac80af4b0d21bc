#include "detect/devices/hokuyo_driver.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <boost/asio/read_until.hpp>
#include <boost/asio/write.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "detect/devices/scip_protocol.h"

namespace lookout::devices {

namespace asio = boost::asio;

void HokuyoDriverOptions::Validate() const {
  auto bad = [](const std::string& field, const std::string& v, const char* why) {
    throw std::invalid_argument("Hokuyo driver: " + field + " = " + v + " " + why);
  };
  if (device.empty()) bad("device", "''", "must name a serial device");
  if (baud_rate == 0) bad("baud_rate", "0", "must be > 0");
  if (timeout_ms < 1) bad("timeout_ms", std::to_string(timeout_ms), "must be >= 1");
  if (reconnect_interval_ms < 0)
    bad("reconnect_interval_ms", std::to_string(reconnect_interval_ms), "must be >= 0");
  if (start_step < -1 || start_step > 9999)
    bad("start_step", std::to_string(start_step), "must be -1 (AMIN) or 0..9999");
  if (end_step < -1 || end_step > 9999)
    bad("end_step", std::to_string(end_step), "must be -1 (AMAX) or 0..9999");
  if (start_step >= 0 && end_step >= 0 && end_step < start_step)
    bad("end_step", std::to_string(end_step), "must be >= start_step");
  if (cluster < 1 || cluster > 99) bad("cluster", std::to_string(cluster), "must be 1..99");
  if (scan_interval < 0 || scan_interval > 9)
    bad("scan_interval", std::to_string(scan_interval), "must be 0..9");
}

HokuyoDriver::HokuyoDriver(const HokuyoDriverOptions& options) : options_(options) {
  options_.Validate();
  line_.set_clock(options_.clock);
}

HokuyoDriver::~HokuyoDriver() { Close(); }

bool HokuyoDriver::connected() const { return line_.is_open(); }

// The retry interval counts from the failure, so a dead sensor costs one timeout per
// interval however long each timeout is. No QT: the line is presumed dead.
void HokuyoDriver::Drop() { line_.Fail(); }

void HokuyoDriver::Close() {
  if (line_.is_open()) {
    // Stop the stream so that the sensor does not keep sending to nobody; a plain
    // non-blocking write(2), because a full or dead line must not hang the caller.
    const int fd = line_.native_handle();
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    const ssize_t w = ::write(fd, "QT\n", 3);
    (void)w;
  }
  line_.Close();
}

std::vector<std::string> HokuyoDriver::ReadBlock(std::chrono::steady_clock::time_point deadline,
                                                 const std::string& what) {
  for (;;) {
    // A complete reply (ended by an empty line) already buffered?
    auto& buffer = line_.buffer();
    const auto data = buffer.data();
    const std::string pending(asio::buffers_begin(data), asio::buffers_end(data));
    const size_t end = pending.find("\n\n");
    if (end != std::string::npos) {
      buffer.consume(end + 2);
      std::vector<std::string> lines;
      size_t begin = 0;
      while (begin <= end) {
        size_t nl = pending.find('\n', begin);
        if (nl == std::string::npos || nl > end) nl = end;
        std::string l = pending.substr(begin, nl - begin);
        // CR is never a data or sum character (those are 0x30..0x6F), so it is safe
        // to strip: it only appears when a line uses CR LF.
        l.erase(std::remove(l.begin(), l.end(), '\r'), l.end());
        lines.push_back(std::move(l));
        begin = nl + 1;
      }
      return lines;
    }
    std::string error;
    const SerialLine::Wait w = line_.ReadUntil("\n\n", deadline, &error);
    if (w == SerialLine::Wait::kTimeout) {
      ++stats_.timeouts;
      Drop();
      throw HokuyoTimeout("Hokuyo: no " + what + " from " + options_.device + " within " +
                          std::to_string(options_.timeout_ms) + " ms");
    }
    if (w == SerialLine::Wait::kError) {
      Drop();
      throw HokuyoTimeout("Hokuyo: read from " + options_.device + " failed: " + error);
    }
  }
}

std::vector<std::string> HokuyoDriver::Exchange(const std::string& command,
                                                const std::vector<std::string>& ok_status,
                                                std::string* status_out) {
  const auto deadline =
      line_.Now() + std::chrono::milliseconds(options_.timeout_ms);
  std::string error;
  if (!line_.Write(command + "\n", &error)) {
    Drop();
    throw HokuyoTimeout("Hokuyo: write to " + options_.device + " failed: " + error);
  }
  for (;;) {
    auto lines = ReadBlock(deadline, "reply to '" + command + "'");
    // The echo may follow the remains of a scan cut off by an earlier client: look for it
    // anywhere in the block, and skip blocks that answer something else (old MD scans).
    const auto echo = std::find(lines.begin(), lines.end(), command);
    if (echo == lines.end() || echo + 1 == lines.end()) continue;
    const auto status = ScipParseStatus(*(echo + 1));
    if (!status) throw HokuyoError("Hokuyo: '" + command + "': bad status line '" + *(echo + 1) + "'");
    if (std::find(ok_status.begin(), ok_status.end(), *status) == ok_status.end())
      throw HokuyoError("Hokuyo: '" + command + "': status " + *status);
    if (status_out) *status_out = *status;
    return std::vector<std::string>(echo + 2, lines.end());
  }
}

namespace {
int IntField(const std::map<std::string, std::string>& info, const char* name) {
  const auto it = info.find(name);
  int v = 0;
  if (it == info.end()) throw HokuyoError(std::string("Hokuyo: PP lacks ") + name);
  const auto* b = it->second.data();
  const auto [p, ec] = std::from_chars(b, b + it->second.size(), v);
  if (ec != std::errc() || p != b + it->second.size())
    throw HokuyoError(std::string("Hokuyo: PP ") + name + " = '" + it->second + "' is not a number");
  return v;
}
}  // namespace

void HokuyoDriver::Connect() {
  Close();
  try {
    line_.Open(options_.device, options_.baud_rate);
  } catch (const std::runtime_error& e) {
    throw HokuyoTimeout(std::string("Hokuyo: ") + e.what());
  }
  try {
    // "0E": a sensor already in SCIP 2.0 may refuse the switch; either way it speaks 2.0.
    Exchange("SCIP2.0", {"00", "0E"});
    Exchange("QT", {"00"});
    std::map<std::string, std::string> info;
    const auto r = ScipParseInfo(Exchange("PP", {"00"}), &info);
    if (!r.ok()) throw HokuyoError("Hokuyo: PP: " + r.message);
    HokuyoParameters p;
    p.model = info.count("MODL") ? info["MODL"] : "";
    p.min_step = IntField(info, "AMIN");
    p.max_step = IntField(info, "AMAX");
    p.front_step = IntField(info, "AFRT");
    p.steps_per_turn = IntField(info, "ARES");
    p.min_range_mm = IntField(info, "DMIN");
    p.max_range_mm = IntField(info, "DMAX");
    p.scan_rpm = info.count("SCAN") ? IntField(info, "SCAN") : 0;
    if (p.steps_per_turn <= 0 || p.max_step < p.min_step || p.max_range_mm <= p.min_range_mm)
      throw HokuyoError("Hokuyo: PP values are inconsistent");
    const int start = options_.start_step < 0 ? p.min_step : options_.start_step;
    const int end = options_.end_step < 0 ? p.max_step : options_.end_step;
    if (start < p.min_step || end > p.max_step || end < start)
      throw HokuyoError("Hokuyo: steps " + std::to_string(start) + ".." + std::to_string(end) +
                        " outside the sensor's " + std::to_string(p.min_step) + ".." +
                        std::to_string(p.max_step));
    params_ = p;
    start_ = start;
    end_ = end;
    cluster_ = options_.cluster;
    Exchange("BM", {"00", "02"});  // "02": the laser was already on
    const std::string md = FormatScipMd(start_, end_, cluster_, options_.scan_interval, 0);
    // "99": the acknowledgement was lost and the first scan answered; it is dropped.
    Exchange(md.substr(0, md.size() - 1), {"00", "99"});
  } catch (const HokuyoError&) {
    Close();
    throw;
  } catch (...) {
    if (line_.is_open()) Drop();
    throw;
  }
  ever_connected_ = true;
}

void HokuyoDriver::EnsureConnected() {
  if (connected()) return;
  if (!line_.MayRetry(std::chrono::milliseconds(options_.reconnect_interval_ms)))
    throw HokuyoTimeout("Hokuyo: " + options_.device + " not connected (waiting to reconnect)");
  line_.MarkAttempt();
  const auto attempt = line_.Now();
  const bool again = ever_connected_;
  try {
    Connect();
  } catch (...) {
    // A failed reconnect counts the interval from its start, so that a unit that came
    // back while the attempt waited out its timeout is tried again one interval after the
    // last try (not one interval plus one timeout). Still at most one timeout per
    // interval, since the timeout is shorter; when it is not, from the failure.
    if (options_.timeout_ms < options_.reconnect_interval_ms) line_.RetryFrom(attempt);
    throw;
  }
  if (again) ++stats_.reconnects;
}

void HokuyoDriver::ConvertScan(const std::vector<uint32_t>& values, LaserScan* out) const {
  const double step = 2.0 * std::numbers::pi / params_.steps_per_turn;
  *out = LaserScan{};
  out->start_angle = (start_ - params_.front_step) * step;
  out->angle_increment = cluster_ * step;
  out->min_range = static_cast<float>(params_.min_range_mm / 1000.0);
  out->max_range = static_cast<float>(params_.max_range_mm / 1000.0);
  out->ranges.resize(values.size());
  const auto dmin = static_cast<uint32_t>(params_.min_range_mm);
  const auto dmax = static_cast<uint32_t>(params_.max_range_mm);
  for (size_t i = 0; i < values.size(); ++i) {
    const uint32_t v = values[i];
    if (v < dmin)
      out->ranges[i] = std::numeric_limits<float>::quiet_NaN();  // an error code
    else if (v > dmax)
      out->ranges[i] = std::numeric_limits<float>::infinity();   // no return
    else
      out->ranges[i] = static_cast<float>(v / 1000.0);
  }
}

bool HokuyoDriver::ParseScanBlock(const std::vector<std::string>& lines, LaserScan* out) {
  // An MD scan block: echo (MD...), "99b", timestamp, data. Anything else (a late reply,
  // the remains of a cut block) is skipped without counting.
  size_t k = 0;
  while (k + 1 < lines.size() && !(lines[k].rfind("MD", 0) == 0 && lines[k + 1] == "99b")) ++k;
  if (k + 1 >= lines.size()) return false;
  ScipScan scan;
  const auto r = ParseScipScan(
      std::vector<std::string>(lines.begin() + static_cast<long>(k) + 2, lines.end()), &scan);
  const size_t expected = static_cast<size_t>(ScipValueCount(start_, end_, cluster_));
  if (r.error == ScipError::kChecksum) {
    ++stats_.checksum_errors;
    last_error_ = "Hokuyo: scan skipped: " + r.message;
    return false;
  }
  if (!r.ok() || scan.values.size() != expected) {
    ++stats_.malformed;
    last_error_ = "Hokuyo: scan skipped: " +
                  (r.ok() ? std::to_string(scan.values.size()) + " values, expected " +
                                std::to_string(expected)
                          : r.message);
    return false;
  }
  ConvertScan(scan.values, out);
  out->timestamp =
      std::chrono::duration<double>(line_.Now().time_since_epoch()).count();
  sensor_ms_ = scan.timestamp_ms;
  return true;
}


bool HokuyoDriver::BlockBuffered() const {
  const auto data = line_.buffer().data();
  const std::string pending(asio::buffers_begin(data), asio::buffers_end(data));
  return pending.find("\n\n") != std::string::npos;
}

bool HokuyoDriver::ReadScan(LaserScan* out) {
  try {
    EnsureConnected();
    const auto deadline =
        line_.Now() + std::chrono::milliseconds(options_.timeout_ms);
    while (!ParseScanBlock(ReadBlock(deadline, "scan"), out)) {
    }
    if (options_.newest_only) {
      // Newer scans already here replace this one; never waits.
      LaserScan newer;
      for (line_.ReadAvailable(); BlockBuffered(); line_.ReadAvailable()) {
        if (ParseScanBlock(ReadBlock(deadline, "scan"), &newer)) {
          std::swap(*out, newer);
          ++stats_.stale;
        }
      }
    }
    ++stats_.scans;
    return true;
  } catch (const std::exception& e) {
    last_error_ = e.what();
    return false;
  }
}

}  // namespace lookout::devices
