// The Hokuyo SCIP 2.0 protocol (Communication Protocol Specification for SCIP2.0,
// C-42-03320B), as far as the UTM-30LX driver and emulator use it; shared by both.
//
// Commands are ASCII lines ending in LF (the sensor also takes CR or CR LF): "SCIP2.0",
// "VV", "PP", "II", "BM" (laser on), "QT" (laser off, ends MD), "RS" (reset),
// "GDssssEEEEcc" (one scan: start step, end step, cluster count) and "MDssssEEEEccinn"
// (continuous: + scan interval, 1 digit, and number of scans, 2 digits, 00 = unlimited).
// An optional ";string" after the parameters is echoed back.
//
// A reply is: the echo of the command line, LF; the status (2 chars) + its sum, LF; data
// lines, each followed by its sum and LF; then an empty line (two LF end a reply).
// Sum of a line = ((sum of its data bytes) & 0x3F) + 0x30, so it is always in 0x30..0x6F
// and never a line terminator. Status "00" is success, "99" marks an MD scan block, other
// values are errors. A scan reply's data is: a timestamp line (4-char encoded, ms, 24-bit
// wrapping) and the range values in 3-char (GD/MD) encoding, cut into lines of at most 64
// data characters; a value may be split across two lines, so the data parts are joined
// before decoding. Each encoded char minus 0x30 carries 6 bits, most significant first.
//
// PP / VV / II answer "NAME:value;" lines followed by the sum. The sum of such a line
// covers the characters before the ';' (the specification's rule); ScipParseInfo also
// accepts a sum that includes the ';', as some firmware sends.
//
// Everything here is pure and thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lookout::devices {

inline constexpr int kScipLineChars = 64;  // data characters per line, at most

// ((sum of bytes) & 0x3F) + 0x30.
char ScipChecksum(std::string_view bytes);

// `value` in `chars` (1..4) characters of 6 bits each. Throws std::invalid_argument when
// chars is out of range or the value does not fit (>= 2^(6*chars)).
std::string ScipEncode(uint32_t value, int chars);
// Decodes 1..4 characters; nullopt for another length or a character outside 0x30..0x6F.
std::optional<uint32_t> ScipDecode(std::string_view chars);

// `data` + its sum + LF.
std::string ScipLine(std::string_view data);
// Splits a received line (without LF) into its data and checks the trailing sum. False
// for an empty line or a sum mismatch; `data` is set either way (when non-empty).
bool ScipCheckLine(std::string_view line, std::string_view* data);

// Command lines, LF included. Throws std::invalid_argument for out-of-range fields
// (steps 0..9999, cluster 0..99, interval 0..9, scans 0..99). A non-empty `tag` is
// appended as ";tag" (the sensor echoes it; at most 16 characters).
std::string FormatScipGd(int start_step, int end_step, int cluster, const std::string& tag = "");
std::string FormatScipMd(int start_step, int end_step, int cluster, int interval, int scans,
                         const std::string& tag = "");

// Number of values a GD/MD reply carries: ceil((end - start + 1) / max(cluster, 1)).
int ScipValueCount(int start_step, int end_step, int cluster);

// The scan data of a GD or MD reply: the timestamp line then the data lines, each as
// received (data + sum, no LF), in the order they came. Encoding: 3 (GD/MD) or 2 (GS/MS).
// The whole data block as the sensor sends it (timestamp line, data lines; no final LF).
std::string FormatScipScanData(uint32_t timestamp_ms, const std::vector<uint32_t>& values,
                               int encoding = 3);

struct ScipScan {
  uint32_t timestamp_ms = 0;
  std::vector<uint32_t> values;  // millimetres, or the sensor's error codes (< DMIN)
};

enum class ScipError { kNone, kChecksum, kMalformed };

struct ScipResult {
  ScipError error = ScipError::kNone;
  std::string message;  // empty when ok
  bool ok() const { return error == ScipError::kNone; }
};

// Parses the lines after the status line of one GD/MD reply (the empty terminating line
// excluded). Never throws: a sum mismatch is kChecksum (with the line number), a missing
// timestamp, a character outside the alphabet or a data length not a multiple of the
// encoding is kMalformed. `out` is complete only when the result is ok.
ScipResult ParseScipScan(const std::vector<std::string>& lines, ScipScan* out, int encoding = 3);

// The status line ("00P"): the 2-char status when its sum is right, else nullopt.
// A 1-char status without sum (some SCIP 1.1-era replies, e.g. "0") is returned as is.
std::optional<std::string> ScipParseStatus(std::string_view line);

// PP / VV / II data lines "NAME:value;" + sum -> {NAME: value}. kChecksum or kMalformed
// for a bad line (the map then holds the lines before it).
ScipResult ScipParseInfo(const std::vector<std::string>& lines,
                         std::map<std::string, std::string>* out);
// "NAME:value;" + sum + LF, as the sensor sends it.
std::string FormatScipInfoLine(const std::string& name, const std::string& value);

}  // namespace lookout::devices
