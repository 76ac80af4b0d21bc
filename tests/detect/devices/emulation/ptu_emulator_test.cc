#include "detect/devices/emulation/ptu_emulator.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "detect/devices/ptu_protocol.h"
#include "tests/detect/devices/emulator_test_support.h"

namespace lookout::devices {
namespace {

// Emulators on a ManualClock, driven through Feed() without a terminal.
TEST(PtuEmulatorTest, EchoesAndRepliesVerboseByDefault) {
  ManualClock clock;
  PtuEmulatorOptions o;
  o.clock = clock.fn();
  PtuEmulator emu(o);
  EXPECT_EQ(emu.Feed("PP "), "PP * Current Pan position is 0\r\n");
  EXPECT_EQ(emu.Feed("ED "), "ED *\r\n");
  EXPECT_EQ(emu.Feed("FT "), "*\r\n");
  EXPECT_EQ(emu.Feed("PP\n"), "* 0\r\n");
  EXPECT_EQ(emu.Feed("PR "), "* 185.1428\r\n");
  EXPECT_EQ(emu.Feed("PN PX "), "* -3090\r\n* 3090\r\n");
}

TEST(PtuEmulatorTest, ErrorsForLimitsUnknownCommandsAndBadArguments) {
  PtuEmulator emu;
  emu.Feed("ED FT ");
  auto r = ParsePtuReply(emu.Feed("PP4000 "));
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->ok);
  EXPECT_EQ(r->text, "Maximum allowable Pan position exceeded");
  r = ParsePtuReply(emu.Feed("XY "));
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->ok);
  EXPECT_EQ(r->text, "Illegal Command");
  r = ParsePtuReply(emu.Feed("PS12x "));
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->ok);
}

TEST(PtuEmulatorTest, MovesInClockTimeAndAwaitAnswersWhenStopped) {
  ManualClock clock;
  PtuEmulatorOptions o;
  o.clock = clock.fn();
  o.pan = {-3090, 3090, 1000, 2000};
  PtuEmulator emu(o);
  emu.Feed("ED FT ");
  EXPECT_EQ(emu.Feed("PP1000 "), "*\r\n");
  EXPECT_EQ(emu.Feed("A "), "");  // waits for the move
  *clock.now = 0.5;
  EXPECT_EQ(emu.Poll(), "");
  EXPECT_GT(emu.pan_steps(), 0);
  EXPECT_LT(emu.pan_steps(), 1000);
  *clock.now = 2.0;  // 1000 steps: 1.0 + 0.5 s
  EXPECT_EQ(emu.Poll(), "*\r\n");
  EXPECT_EQ(emu.Feed("PP "), "* 1000\r\n");
}

TEST(PtuEmulatorTest, SlavedModeHoldsPositionsUntilAwait) {
  ManualClock clock;
  PtuEmulatorOptions o;
  o.clock = clock.fn();
  PtuEmulator emu(o);
  emu.Feed("ED FT S ");
  emu.Feed("PP500 ");
  *clock.now = 1.0;
  emu.Poll();
  EXPECT_EQ(emu.pan_steps(), 0);
  emu.Feed("A ");
  *clock.now = 5.0;
  EXPECT_EQ(emu.Poll(), "*\r\n");
  EXPECT_EQ(emu.pan_steps(), 500);
}

TEST(PtuEmulatorTest, SilentUnitAnswersNothing) {
  PtuEmulator emu;
  emu.SetSilent(true);
  EXPECT_EQ(emu.Feed("PP "), "");
  emu.SetSilent(false);
  EXPECT_NE(emu.Feed("PP "), "");
}

TEST(PtuEmulatorTest, OpensAPseudoTerminalAndLink) {
  PtuEmulatorOptions o;
  o.link_path = (std::filesystem::temp_directory_path() / "lookout-ptu-emulator-test-link").string();
  PtuEmulator emu(o);
  emu.Start();
  EXPECT_NE(emu.slave_path().find("/dev/pts/"), std::string::npos);
  EXPECT_EQ(std::filesystem::read_symlink(o.link_path).string(), emu.slave_path());
  emu.Stop();
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(o.link_path)));
}

TEST(PtuProtocolTest, ParsesRepliesWithAndWithoutEcho) {
  auto r = ParsePtuReply("PP * Current Pan position is -22");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->ok);
  EXPECT_EQ(PtuReplyValue(r->text), -22);
  r = ParsePtuReply("! Illegal Command");
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->ok);
  EXPECT_FALSE(ParsePtuReply("PP"));
  EXPECT_FALSE(PtuReplyValue("ASCII terse mode"));
  EXPECT_NEAR(PtuStepsToRadians(PtuRadiansToSteps(0.7, 185.1428), 185.1428), 0.7, 1e-12);
  EXPECT_NEAR(PtuStepsToRadians(3090, 185.1428), 2.7735766, 1e-6);
}

}  // namespace
}  // namespace lookout::devices
