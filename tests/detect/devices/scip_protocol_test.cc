#include "detect/devices/scip_protocol.h"

#include <gtest/gtest.h>

#include "tests/detect/devices/emulator_test_support.h"

namespace lookout::devices {
namespace {

TEST(ScipProtocolTest, ChecksumOfKnownStrings) {
  // By the rule ((sum) & 0x3F) + 0x30: "00" = 0x60 -> 'P', "99" = 0x72 -> 'b',
  // "0E" = 0x75 -> 'e' (the status lines "00P", "99b", "0Ee" of the specification).
  EXPECT_EQ(ScipChecksum("00"), 'P');
  EXPECT_EQ(ScipChecksum("99"), 'b');
  EXPECT_EQ(ScipChecksum("0E"), 'e');
  // 'A'+'M'+'I'+'N'+':'+'0' = 399; 399 & 63 = 15 -> '?'.
  EXPECT_EQ(ScipChecksum("AMIN:0"), '?');
  EXPECT_EQ(ScipChecksum(""), '0');
  EXPECT_EQ(ScipLine("00"), "00P\n");
  EXPECT_EQ(FormatScipInfoLine("AMIN", "0"), "AMIN:0;?\n");
}

TEST(ScipProtocolTest, EncodesTheSpecificationExamplesAndRoundTrips) {
  EXPECT_EQ(ScipEncode(1234, 2), "CB");
  EXPECT_EQ(ScipEncode(5432, 3), "1Dh");
  EXPECT_EQ(ScipEncode(16000000, 4), "m2@0");
  EXPECT_EQ(ScipDecode("CB"), 1234u);
  EXPECT_EQ(ScipDecode("1Dh"), 5432u);
  EXPECT_EQ(ScipDecode("m2@0"), 16000000u);
  for (int chars = 1; chars <= 4; ++chars) {
    const uint32_t max = (1u << (6 * chars)) - 1;
    for (uint32_t v : {0u, 1u, 63u, 64u, 4095u, 65533u, 262143u, 16777215u}) {
      if (v > max) {
        EXPECT_THROW(ScipEncode(v, chars), std::invalid_argument);
        continue;
      }
      EXPECT_EQ(ScipDecode(ScipEncode(v, chars)), v) << v << " in " << chars;
    }
  }
  EXPECT_FALSE(ScipDecode(""));
  EXPECT_FALSE(ScipDecode("00000"));
  EXPECT_FALSE(ScipDecode("0\n"));    // below 0x30
  EXPECT_FALSE(ScipDecode("0p"));     // above 0x6F
  EXPECT_THROW(ScipEncode(1, 5), std::invalid_argument);
}

TEST(ScipProtocolTest, FormatsCommands) {
  EXPECT_EQ(FormatScipGd(0, 1080, 1), "GD0000108001\n");
  EXPECT_EQ(FormatScipMd(44, 725, 3, 1, 0), "MD0044072503100\n");
  EXPECT_EQ(FormatScipMd(0, 1080, 1, 0, 5, "abc"), "MD0000108001005;abc\n");
  EXPECT_THROW(FormatScipGd(0, 10000, 1), std::invalid_argument);
  EXPECT_THROW(FormatScipMd(0, 1080, 100, 0, 0), std::invalid_argument);
  EXPECT_EQ(ScipValueCount(0, 1080, 1), 1081);
  EXPECT_EQ(ScipValueCount(0, 1080, 3), 361);
  EXPECT_EQ(ScipValueCount(0, 1080, 0), 1081);
}

TEST(ScipProtocolTest, ScanDataRoundTripWithValuesSplitAcrossLines) {
  std::vector<uint32_t> values;
  for (uint32_t i = 0; i < 1081; ++i) values.push_back((i * 7919u) % 60001u);
  const std::string block = FormatScipScanData(123456, values);
  const auto lines = Lines(block);
  // 1081 * 3 = 3243 characters: 50 full lines of 64 and one of 43, after the timestamp.
  ASSERT_EQ(lines.size(), 1u + 51u);
  EXPECT_EQ(lines[1].size(), 65u);
  EXPECT_EQ(lines.back().size(), 44u);
  ScipScan scan;
  const auto r = ParseScipScan(lines, &scan);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(scan.timestamp_ms, 123456u);
  EXPECT_EQ(scan.values, values);
}

TEST(ScipProtocolTest, HandBuiltValueSplitAcrossTwoLines) {
  // 22 values of 3 chars = 66 characters: the 22nd value ("1Dh" = 5432) is cut after
  // "1" at the 64-character line end and continues with "Dh" on the next line.
  std::string data;
  for (int i = 0; i < 21; ++i) data += "CB0";  // (19 << 12) | (18 << 6) = 78976
  data += "1Dh";
  std::vector<std::string> lines = {"0000" + std::string(1, ScipChecksum("0000")),
                                    data.substr(0, 64) + ScipChecksum(data.substr(0, 64)),
                                    data.substr(64) + ScipChecksum(data.substr(64))};
  EXPECT_EQ(data.substr(64), "Dh");
  ScipScan scan;
  ASSERT_TRUE(ParseScipScan(lines, &scan).ok());
  ASSERT_EQ(scan.values.size(), 22u);
  EXPECT_EQ(scan.values[0], (19u << 12) | (18u << 6));
  EXPECT_EQ(scan.values[21], 5432u);
}

TEST(ScipProtocolTest, CorruptedSumAndMalformedLinesAreErrorsNotCrashes) {
  const std::vector<uint32_t> values(100, 1500);
  auto lines = Lines(FormatScipScanData(42, values));
  ScipScan scan;
  auto bad = lines;
  bad[2].back() = bad[2].back() == '0' ? '1' : '0';
  auto r = ParseScipScan(bad, &scan);
  EXPECT_EQ(r.error, ScipError::kChecksum);
  EXPECT_NE(r.message.find("data line 2"), std::string::npos) << r.message;
  bad = lines;
  bad[0][0] = 'x';  // timestamp corrupted: its sum no longer matches
  EXPECT_EQ(ParseScipScan(bad, &scan).error, ScipError::kChecksum);
  // A data line that lost a character (sum recomputed so that only the length is wrong).
  bad = lines;
  std::string d = bad.back().substr(0, bad.back().size() - 2);
  bad.back() = d + ScipChecksum(d);
  EXPECT_EQ(ParseScipScan(bad, &scan).error, ScipError::kMalformed);
  EXPECT_EQ(ParseScipScan({}, &scan).error, ScipError::kMalformed);
  EXPECT_EQ(ParseScipScan({"0"}, &scan).error, ScipError::kMalformed);
  EXPECT_EQ(ParseScipScan({lines[0], ""}, &scan).error, ScipError::kMalformed);
  std::string longline(70, '0');
  EXPECT_EQ(ParseScipScan({lines[0], longline}, &scan).error, ScipError::kMalformed);
  // Characters outside the alphabet with a matching sum.
  const std::string weird = "~~~";
  EXPECT_EQ(ParseScipScan({lines[0], weird + ScipChecksum(weird)}, &scan).error,
            ScipError::kMalformed);
  EXPECT_TRUE(ParseScipScan({lines[0]}, &scan).ok());  // a scan of no values
  EXPECT_TRUE(scan.values.empty());
}

TEST(ScipProtocolTest, ParsesStatusAndInfoLines) {
  EXPECT_EQ(ScipParseStatus("00P"), "00");
  EXPECT_EQ(ScipParseStatus("99b"), "99");
  EXPECT_FALSE(ScipParseStatus("00Q"));
  EXPECT_FALSE(ScipParseStatus(""));
  std::map<std::string, std::string> info;
  const auto lines = Lines(FormatScipInfoLine("MODL", "UTM-30LX") +
                           FormatScipInfoLine("AMAX", "1080"));
  ASSERT_TRUE(ScipParseInfo(lines, &info).ok());
  EXPECT_EQ(info["MODL"], "UTM-30LX");
  EXPECT_EQ(info["AMAX"], "1080");
  // A sum that includes the ';' is accepted too.
  info.clear();
  ASSERT_TRUE(ScipParseInfo({std::string("DMIN:23;") + ScipChecksum("DMIN:23;")}, &info).ok());
  EXPECT_EQ(info["DMIN"], "23");
  EXPECT_EQ(ScipParseInfo({"DMIN:23;!"}, &info).error, ScipError::kChecksum);
  EXPECT_EQ(ScipParseInfo({"garbage"}, &info).error, ScipError::kMalformed);
}

}  // namespace
}  // namespace lookout::devices
