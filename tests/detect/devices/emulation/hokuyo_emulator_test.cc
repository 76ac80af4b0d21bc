#include "detect/devices/emulation/hokuyo_emulator.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "detect/devices/scip_protocol.h"
#include "tests/detect/devices/emulator_test_support.h"

namespace lookout::devices {
namespace {

// A UTM-30LX-shaped scan: beam i at 2 m + i mm, with a few special beams.
bool TestScan(double, LaserScan* s) {
  s->start_angle = -135.0 * std::numbers::pi / 180.0;
  s->angle_increment = 0.25 * std::numbers::pi / 180.0;
  s->min_range = 0.1f;
  s->max_range = 30.0f;
  s->ranges.resize(1081);
  for (size_t i = 0; i < s->ranges.size(); ++i) s->ranges[i] = 2.0f + 0.001f * static_cast<float>(i);
  s->ranges[10] = std::numeric_limits<float>::infinity();  // no return
  s->ranges[11] = std::numeric_limits<float>::quiet_NaN();  // invalid
  s->ranges[12] = 0.0f;                                     // invalid (simulator style)
  s->ranges[13] = 30.0f;                                    // at max_range: no return
  return true;
}

// The values of a GD/MD reply block (echo, status, data, empty line).
ScipScan ParseBlock(const std::string& block, std::string* status) {
  auto lines = Lines(block);
  EXPECT_GE(lines.size(), 3u);
  EXPECT_TRUE(lines.back().empty());
  *status = ScipParseStatus(lines[1]).value_or("??");
  ScipScan scan;
  const auto r = ParseScipScan(std::vector<std::string>(lines.begin() + 2, lines.end() - 1), &scan);
  EXPECT_TRUE(r.ok()) << r.message;
  return scan;
}

TEST(HokuyoEmulatorTest, AnswersModeVersionParametersAndUnknownCommands) {
  HokuyoEmulator emu;
  EXPECT_EQ(emu.Feed("SCIP2.0\n"), "SCIP2.0\n00P\n\n");
  EXPECT_EQ(emu.Feed("XY\n"), "XY\n0Ee\n\n");
  EXPECT_EQ(emu.Feed("QT;hello\r\n"), "QT;hello\n00P\n\n");  // tag echoed, CR LF taken
  const auto pp = Lines(emu.Feed("PP\n"));
  ASSERT_GE(pp.size(), 4u);
  EXPECT_EQ(pp[0], "PP");
  EXPECT_EQ(pp[1], "00P");
  EXPECT_TRUE(pp.back().empty());
  std::map<std::string, std::string> info;
  ASSERT_TRUE(ScipParseInfo(std::vector<std::string>(pp.begin() + 2, pp.end() - 1), &info).ok());
  EXPECT_EQ(info["MODL"], "UTM-30LX");
  EXPECT_EQ(info["AMIN"], "0");
  EXPECT_EQ(info["AMAX"], "1080");
  EXPECT_EQ(info["ARES"], "1440");
  EXPECT_EQ(info["AFRT"], "540");
  EXPECT_EQ(info["DMIN"], "23");
  EXPECT_EQ(info["DMAX"], "60000");
  EXPECT_EQ(info["SCAN"], "2400");
  const auto vv = Lines(emu.Feed("VV\n"));
  info.clear();
  ASSERT_TRUE(ScipParseInfo(std::vector<std::string>(vv.begin() + 2, vv.end() - 1), &info).ok());
  EXPECT_EQ(info["PROT"], "SCIP 2.0");
  EXPECT_TRUE(info.count("VEND") && info.count("PROD") && info.count("FIRM") && info.count("SERI"));
}

TEST(HokuyoEmulatorTest, LaserOnOffAndGdServesTheSourceScan) {
  ManualClock clock;
  HokuyoEmulatorOptions o;
  o.clock = clock.fn();
  o.source = TestScan;
  HokuyoEmulator emu(o);
  EXPECT_EQ(emu.Feed("GD0000108001\n"), "GD0000108001\n10Q\n\n");  // laser off
  EXPECT_EQ(emu.Feed("BM\n"), "BM\n00P\n\n");
  EXPECT_EQ(emu.Feed("BM\n"), "BM\n02R\n\n");  // already on
  EXPECT_TRUE(emu.laser_on());
  *clock.now = 1.5;
  std::string status;
  const auto scan = ParseBlock(emu.Feed("GD0000108001\n"), &status);
  EXPECT_EQ(status, "00");
  EXPECT_EQ(scan.timestamp_ms, 1500u);
  ASSERT_EQ(scan.values.size(), 1081u);
  EXPECT_EQ(scan.values[0], 2000u);
  EXPECT_EQ(scan.values[1080], 3080u);
  EXPECT_EQ(scan.values[10], HokuyoEmulator::kNoReturnCode);
  EXPECT_EQ(scan.values[11], HokuyoEmulator::kErrorCode);
  EXPECT_EQ(scan.values[12], HokuyoEmulator::kErrorCode);
  EXPECT_EQ(scan.values[13], HokuyoEmulator::kNoReturnCode);
  // A sub-range with clusters of 3: the smallest valid reading of each cluster.
  const auto part = ParseBlock(emu.Feed("GD0009002003\n"), &status);
  ASSERT_EQ(part.values.size(), 4u);  // steps 9..20
  EXPECT_EQ(part.values[0], 2009u);  // 9 valid, 10 no return, 11 invalid
  EXPECT_EQ(part.values[1], 2014u);  // 12 invalid, 13 no return, 14
  EXPECT_EQ(part.values[3], 2018u);
  EXPECT_EQ(emu.Feed("QT\n"), "QT\n00P\n\n");
  EXPECT_FALSE(emu.laser_on());
}

TEST(HokuyoEmulatorTest, ParameterErrors) {
  HokuyoEmulator emu;
  emu.Feed("BM\n");
  auto status = [&](const std::string& cmd) { return Lines(emu.Feed(cmd + "\n")).at(1).substr(0, 2); };
  EXPECT_EQ(status("GD00x0108001"), "01");
  EXPECT_EQ(status("GD000010x001"), "02");
  EXPECT_EQ(status("GD00001080"), "03");
  EXPECT_EQ(status("GD0000108101"), "04");
  EXPECT_EQ(status("GD0500040001"), "05");
  EXPECT_EQ(status("MD00001080010"), "07");
  EXPECT_EQ(status("MD000010800100"), "07");
  EXPECT_EQ(status("MD0000108001x00"), "06");
  EXPECT_EQ(status("GD"), "01");
  EXPECT_FALSE(emu.streaming());
}

TEST(HokuyoEmulatorTest, MdStreamsAtTheScanRateOfItsClockAndCountsDown) {
  ManualClock clock;
  HokuyoEmulatorOptions o;
  o.clock = clock.fn();
  o.source = TestScan;
  HokuyoEmulator emu(o);
  EXPECT_EQ(emu.Feed("MD0000108001002;x\n"), "MD0000108001002;x\n00P\n\n");
  EXPECT_TRUE(emu.laser_on());  // MD turns the laser on
  std::string first = emu.Poll();
  auto lines = Lines(first);
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines[0], "MD0000108001001;x");  // one scan left
  EXPECT_EQ(lines[1], "99b");
  std::string status;
  EXPECT_EQ(ParseBlock(first, &status).values.size(), 1081u);
  EXPECT_EQ(status, "99");
  EXPECT_EQ(emu.Poll(), "");  // the next is due 1/40 s later
  *clock.now = 0.02;
  EXPECT_EQ(emu.Poll(), "");
  *clock.now = 0.025;
  lines = Lines(emu.Poll());
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "MD0000108001000;x");
  EXPECT_FALSE(emu.streaming());  // two scans asked for, two sent
  *clock.now = 1.0;
  EXPECT_EQ(emu.Poll(), "");
  // Unlimited, with interval 1 (every other revolution); QT ends it.
  emu.Feed("MD0000108001100\n");
  EXPECT_NE(emu.Poll(), "");
  *clock.now = 1.03;
  EXPECT_EQ(emu.Poll(), "");
  *clock.now = 1.05;
  lines = Lines(emu.Poll());
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "MD0000108001100");
  emu.Feed("QT\n");
  *clock.now = 2.0;
  EXPECT_EQ(emu.Poll(), "");
  EXPECT_EQ(emu.scans_sent(), 4);
}

TEST(HokuyoEmulatorTest, ExhaustedSourceStopsScans) {
  int left = 1;
  HokuyoEmulatorOptions o;
  o.source = [&left](double t, LaserScan* s) { return left-- > 0 && TestScan(t, s); };
  HokuyoEmulator emu(o);
  emu.Feed("BM\n");
  EXPECT_EQ(Lines(emu.Feed("GD0000108001\n")).at(1), "00P");
  EXPECT_EQ(Lines(emu.Feed("GD0000108001\n")).at(1), "50U");  // dry: status 50
}

TEST(HokuyoEmulatorTest, CorruptionSwitchBreaksDataSums) {
  HokuyoEmulatorOptions o;
  o.source = TestScan;
  HokuyoEmulator emu(o);
  emu.Feed("BM\n");
  emu.SetCorruptEvery(5);
  auto lines = Lines(emu.Feed("GD0000108001\n"));
  ScipScan scan;
  EXPECT_EQ(ParseScipScan(std::vector<std::string>(lines.begin() + 2, lines.end() - 1), &scan).error,
            ScipError::kChecksum);
  emu.SetCorruptEvery(0);
  lines = Lines(emu.Feed("GD0000108001\n"));
  EXPECT_TRUE(ParseScipScan(std::vector<std::string>(lines.begin() + 2, lines.end() - 1), &scan).ok());
}

TEST(HokuyoEmulatorTest, SilentUnitAnswersNothing) {
  HokuyoEmulator emu;
  emu.SetSilent(true);
  EXPECT_EQ(emu.Feed("PP\n"), "");
  emu.Feed("MD0000108001000\n");
  EXPECT_EQ(emu.Poll(), "");
  emu.SetSilent(false);
  EXPECT_NE(emu.Feed("PP\n"), "");
}

TEST(HokuyoEmulatorTest, OptionsAreValidated) {
  HokuyoEmulatorOptions o;
  o.front_step = 2000;
  EXPECT_THROW(HokuyoEmulator{o}, std::invalid_argument);
  o = {};
  o.scan_rate_hz = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.max_range_mm = 70000;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.min_step = 10;
  o.max_step = 5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(HokuyoEmulatorTest, OpensAPseudoTerminalAndLink) {
  HokuyoEmulatorOptions o;
  o.link_path = (std::filesystem::temp_directory_path() /
                 ("lookout-hokuyo-emulator-test-link-" + std::to_string(::getpid()))).string();
  HokuyoEmulator emu(o);
  emu.Start();
  EXPECT_NE(emu.slave_path().find("/dev/pts/"), std::string::npos);
  EXPECT_EQ(std::filesystem::read_symlink(o.link_path).string(), emu.slave_path());
  emu.Stop();
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(o.link_path)));
}

}  // namespace
}  // namespace lookout::devices
