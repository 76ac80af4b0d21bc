// SCIP 2.0 frames from a Hokuyo (detect/devices/scip_protocol.h): the status line, scan
// data (GD/MD, 3- and 2-char encodings) and PP/VV/II info lines, split at LF as the driver
// splits what the serial line delivers.
#include <map>
#include <string>
#include <vector>

#include "detect/devices/scip_protocol.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lookout::devices;
  const std::string_view text = lookout::fuzz::AsText(data, size);
  std::vector<std::string> lines;
  for (size_t start = 0; start <= text.size();) {
    const size_t lf = text.find('\n', start);
    const size_t end = lf == std::string_view::npos ? text.size() : lf;
    lines.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  if (!lines.empty()) (void)ScipParseStatus(lines.front());
  for (const auto& l : lines) {
    std::string_view payload;
    (void)ScipCheckLine(l, &payload);
    (void)ScipDecode(l.substr(0, 4));
  }
  ScipScan scan;
  (void)ParseScipScan(lines, &scan, 3);
  (void)ParseScipScan(lines, &scan, 2);
  std::map<std::string, std::string> info;
  (void)ScipParseInfo(lines, &info);
  return 0;
}
