#include "detect/devices/scip_protocol.h"

#include <cstdio>
#include <stdexcept>

namespace lookout::devices {
namespace {

std::string Digits(int v, int width, const char* field, int max) {
  if (v < 0 || v > max)
    throw std::invalid_argument(std::string("SCIP: ") + field + " = " + std::to_string(v) +
                                " out of range 0.." + std::to_string(max));
  char buf[16];
  std::snprintf(buf, sizeof buf, "%0*d", width, v);
  return buf;
}

std::string Tag(const std::string& tag) {
  if (tag.empty()) return "";
  if (tag.size() > 16) throw std::invalid_argument("SCIP: tag longer than 16 characters");
  return ";" + tag;
}

}  // namespace

char ScipChecksum(std::string_view bytes) {
  unsigned sum = 0;
  for (char c : bytes) sum += static_cast<unsigned char>(c);
  return static_cast<char>((sum & 0x3F) + 0x30);
}

std::string ScipEncode(uint32_t value, int chars) {
  if (chars < 1 || chars > 4) throw std::invalid_argument("SCIP: encoding must be 1..4 characters");
  if (value >> (6 * chars))
    throw std::invalid_argument("SCIP: value " + std::to_string(value) + " does not fit in " +
                                std::to_string(chars) + " characters");
  std::string out(static_cast<size_t>(chars), '0');
  for (int i = chars - 1; i >= 0; --i) {
    out[static_cast<size_t>(i)] = static_cast<char>((value & 0x3F) + 0x30);
    value >>= 6;
  }
  return out;
}

std::optional<uint32_t> ScipDecode(std::string_view chars) {
  if (chars.empty() || chars.size() > 4) return std::nullopt;
  uint32_t v = 0;
  for (char c : chars) {
    const int d = static_cast<unsigned char>(c) - 0x30;
    if (d < 0 || d > 0x3F) return std::nullopt;
    v = (v << 6) | static_cast<uint32_t>(d);
  }
  return v;
}

std::string ScipLine(std::string_view data) {
  std::string out(data);
  out += ScipChecksum(data);
  out += '\n';
  return out;
}

bool ScipCheckLine(std::string_view line, std::string_view* data) {
  if (line.empty()) return false;
  *data = line.substr(0, line.size() - 1);
  return ScipChecksum(*data) == line.back();
}

std::string FormatScipGd(int start_step, int end_step, int cluster, const std::string& tag) {
  return "GD" + Digits(start_step, 4, "start step", 9999) + Digits(end_step, 4, "end step", 9999) +
         Digits(cluster, 2, "cluster count", 99) + Tag(tag) + "\n";
}

std::string FormatScipMd(int start_step, int end_step, int cluster, int interval, int scans,
                         const std::string& tag) {
  return "MD" + Digits(start_step, 4, "start step", 9999) + Digits(end_step, 4, "end step", 9999) +
         Digits(cluster, 2, "cluster count", 99) + Digits(interval, 1, "scan interval", 9) +
         Digits(scans, 2, "number of scans", 99) + Tag(tag) + "\n";
}

int ScipValueCount(int start_step, int end_step, int cluster) {
  const int c = cluster < 1 ? 1 : cluster;
  const int n = end_step - start_step + 1;
  return n <= 0 ? 0 : (n + c - 1) / c;
}

std::string FormatScipScanData(uint32_t timestamp_ms, const std::vector<uint32_t>& values,
                               int encoding) {
  std::string out = ScipLine(ScipEncode(timestamp_ms & 0xFFFFFF, 4));
  std::string data;
  data.reserve(values.size() * static_cast<size_t>(encoding));
  for (uint32_t v : values) data += ScipEncode(v, encoding);
  for (size_t i = 0; i < data.size(); i += kScipLineChars)
    out += ScipLine(std::string_view(data).substr(i, kScipLineChars));
  return out;
}

ScipResult ParseScipScan(const std::vector<std::string>& lines, ScipScan* out, int encoding) {
  auto fail = [](ScipError e, std::string m) { return ScipResult{e, std::move(m)}; };
  if (encoding != 2 && encoding != 3) return fail(ScipError::kMalformed, "encoding must be 2 or 3");
  out->values.clear();
  if (lines.empty()) return fail(ScipError::kMalformed, "no timestamp line");
  std::string_view data;
  if (lines[0].size() != 5) return fail(ScipError::kMalformed, "timestamp line of " +
                                            std::to_string(lines[0].size()) + " characters");
  if (!ScipCheckLine(lines[0], &data)) return fail(ScipError::kChecksum, "timestamp line: bad sum");
  const auto ts = ScipDecode(data);
  if (!ts) return fail(ScipError::kMalformed, "timestamp line: bad characters");
  out->timestamp_ms = *ts;
  // Join the data parts first: a value may straddle two lines.
  std::string joined;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].size() < 2 || lines[i].size() > kScipLineChars + 1)
      return fail(ScipError::kMalformed, "data line " + std::to_string(i) + " of " +
                                             std::to_string(lines[i].size()) + " characters");
    if (!ScipCheckLine(lines[i], &data))
      return fail(ScipError::kChecksum, "data line " + std::to_string(i) + ": bad sum");
    joined += data;
  }
  if (joined.size() % static_cast<size_t>(encoding) != 0)
    return fail(ScipError::kMalformed, std::to_string(joined.size()) +
                                           " data characters, not a multiple of " +
                                           std::to_string(encoding));
  out->values.reserve(joined.size() / static_cast<size_t>(encoding));
  for (size_t i = 0; i < joined.size(); i += static_cast<size_t>(encoding)) {
    const auto v = ScipDecode(std::string_view(joined).substr(i, static_cast<size_t>(encoding)));
    if (!v) {
      out->values.clear();
      return fail(ScipError::kMalformed, "bad character in value " + std::to_string(i / encoding));
    }
    out->values.push_back(*v);
  }
  return {};
}

std::optional<std::string> ScipParseStatus(std::string_view line) {
  if (line.size() == 1) return std::string(line);
  if (line.size() != 3) return std::nullopt;
  std::string_view data;
  if (!ScipCheckLine(line, &data)) return std::nullopt;
  return std::string(data);
}

ScipResult ScipParseInfo(const std::vector<std::string>& lines,
                         std::map<std::string, std::string>* out) {
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    const size_t semi = l.rfind(';');
    const size_t colon = l.find(':');
    if (semi == std::string::npos || colon == std::string::npos || colon > semi ||
        semi + 2 != l.size())
      return {ScipError::kMalformed, "info line " + std::to_string(i) + " '" + l + "'"};
    const std::string_view before(l.data(), semi);
    const std::string_view with(l.data(), semi + 1);
    if (ScipChecksum(before) != l.back() && ScipChecksum(with) != l.back())
      return {ScipError::kChecksum, "info line " + std::to_string(i) + ": bad sum"};
    (*out)[l.substr(0, colon)] = l.substr(colon + 1, semi - colon - 1);
  }
  return {};
}

std::string FormatScipInfoLine(const std::string& name, const std::string& value) {
  const std::string text = name + ":" + value;
  return text + ";" + ScipChecksum(text) + "\n";
}

}  // namespace lookout::devices
