#include "detect/devices/ptu_driver.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <thread>

#include "detect/devices/emulation/fault_schedule.h"
#include "detect/devices/emulation/ptu_emulator.h"
#include "tests/detect/devices/emulator_test_support.h"

namespace lookout::devices {
namespace {

PtuDriverOptions DriverFor(const std::string& device) {
  PtuDriverOptions o;
  o.device = device;
  o.timeout_ms = 150;
  o.reconnect_interval_ms = 50;
  return o;
}

// An emulated unit (fast axes, so the tests are short) whose one scheduled fault of `kind`
// lasts from 1000 to 2000 s on `clock`.
PtuEmulatorOptions FaultyUnit(const JumpClock& clock, FaultKind kind, double delay_s, uint64_t seed) {
  FaultScheduleOptions fo;
  fo.faults = {{1000, 1000, kind, FaultDevice::kPtu, delay_s, seed}};
  PtuEmulatorOptions eo;
  eo.pan = {-2000, 2500, 3000, 20000};
  eo.clock = clock.fn();
  eo.faults = std::make_shared<const FaultSchedule>(fo);
  return eo;
}

TEST(PtuDriverTest, ConnectsReadsLimitsAndMoves) {
  PtuEmulatorOptions eo;
  eo.pan = {-2000, 2500, 3000, 20000};  // fast, so the test is short
  PtuEmulator emu(eo);
  emu.Start();
  PtuDriverOptions o = DriverFor(emu.slave_path());
  o.pan_speed_steps = 2900;
  o.pan_acceleration_steps = 20000;
  PtuDriver ptu(o);
  ptu.Connect();
  EXPECT_EQ(ptu.pan_min_steps(), -2000);
  EXPECT_EQ(ptu.pan_max_steps(), 2500);
  EXPECT_EQ(ptu.PanSpeed(), 2900);  // written on connect
  ptu.SetPanSteps(700);
  ptu.Await(2000);
  EXPECT_EQ(ptu.PanSteps(), 700);
  EXPECT_NEAR(emu.pan_steps(), 700, 1e-9);
  // Radians through the PanUnit interface, clamped to the limits read from the unit.
  EXPECT_TRUE(ptu.CommandPan(-0.5));
  ptu.Await(2000);
  const auto pan = ptu.ReadPan();
  ASSERT_TRUE(pan);
  EXPECT_NEAR(*pan, -0.5, ptu.StepsToRadians(1));
  EXPECT_TRUE(ptu.CommandPan(-3.0));
  EXPECT_EQ(emu.pan_target_steps(), -2000);
}

TEST(PtuDriverTest, ErrorReplyIsPtuErrorAndConnectionStays) {
  PtuEmulator emu;
  emu.Start();
  PtuDriver ptu(DriverFor(emu.slave_path()));
  ptu.Connect();
  try {
    ptu.SetPanSteps(5000);  // beyond PX: the driver sends it, the unit refuses
    FAIL() << "no error";
  } catch (const PtuError& e) {
    EXPECT_NE(std::string(e.what()).find("Maximum allowable Pan position exceeded"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(ptu.Exchange("QQ"), PtuError);
  EXPECT_TRUE(ptu.connected());
  EXPECT_EQ(ptu.PanSteps(), 0);
}

TEST(PtuDriverTest, SilentUnitTimesOutAndFailsFastUntilRetry) {
  PtuEmulator emu;
  emu.Start();
  PtuDriver ptu(DriverFor(emu.slave_path()));
  ptu.Connect();
  emu.SetSilent(true);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(ptu.PanSteps(), PtuTimeout);
  EXPECT_EQ(ptu.timeouts(), 1);
  EXPECT_FALSE(ptu.connected());
  EXPECT_FALSE(ptu.ReadPan());      // within the reconnect interval: no I/O
  EXPECT_FALSE(ptu.CommandPan(0.1));
  EXPECT_EQ(ptu.timeouts(), 1);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  // Unit back: after the interval the driver reconnects by itself.
  emu.SetSilent(false);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_TRUE(ptu.ReadPan());
  EXPECT_EQ(ptu.reconnects(), 1);
}

TEST(PtuDriverTest, ReconnectsAfterEmulatorRestart) {
  const std::string link =
      (std::filesystem::temp_directory_path() / "lookout-ptu-driver-test-link").string();
  PtuEmulatorOptions eo;
  eo.link_path = link;
  auto emu = std::make_unique<PtuEmulator>(eo);
  emu->Start();
  PtuDriver ptu(DriverFor(link));
  ptu.Connect();
  ptu.SetPanSteps(100);
  emu.reset();  // the unit goes away (its terminal closes)
  EXPECT_FALSE(ptu.ReadPan());
  emu = std::make_unique<PtuEmulator>(eo);  // a new terminal behind the same link
  emu->Start();
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  const auto pan = ptu.ReadPan();
  ASSERT_TRUE(pan);
  EXPECT_EQ(*pan, 0);  // the fresh unit starts at home
  EXPECT_TRUE(ptu.CommandPan(0.2));
  EXPECT_GE(ptu.reconnects(), 1);
}

TEST(PtuDriverTest, MissingDeviceFailsWithItsName) {
  PtuDriver ptu(DriverFor("/nonexistent/ptu"));
  try {
    ptu.Connect();
    FAIL();
  } catch (const PtuTimeout& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ptu"), std::string::npos);
  }
  PtuDriverOptions bad = DriverFor("");
  EXPECT_THROW(PtuDriver{bad}, std::invalid_argument);
}

// A cycle (BeginCycle .. EndCycle) shares one timeout among its calls: a unit that answers
// in more than half of it (a slow fault) gets its read and not its command, which fails
// fast without a timeout or a reconnect and is sent once the unit is fast again; outside
// a cycle the same slow unit takes the command.
TEST(PtuDriverTest, ACycleSpendsAtMostOneTimeoutOnASlowUnit) {
  JumpClock clock;
  PtuEmulator emu(FaultyUnit(clock, FaultKind::kSlow, /*delay_s=*/0.25, /*seed=*/3));
  emu.Start();
  PtuDriverOptions o = DriverFor(emu.slave_path());
  o.timeout_ms = 400;  // the slow replies (0.25 s) are in time, but more than half of it
  PtuDriver ptu(o);
  ptu.Connect();
  ASSERT_TRUE(ptu.CommandPan(ptu.StepsToRadians(100)));
  EXPECT_EQ(emu.pan_target_steps(), 100);

  clock.JumpTo(1000);  // slow from now on
  ASSERT_TRUE(ptu.ReadPan());  // (once the emulator's thread has seen the fault begin)
  for (int cycle = 0; cycle < 2; ++cycle) {
    ptu.BeginCycle();
    EXPECT_TRUE(ptu.ReadPan()) << cycle;
    EXPECT_FALSE(ptu.CommandPan(ptu.StepsToRadians(200))) << cycle;  // not sent
    ptu.EndCycle();
    EXPECT_EQ(emu.pan_target_steps(), 100);
  }
  EXPECT_EQ(ptu.budget_skips(), 2);
  EXPECT_EQ(ptu.timeouts(), 0);
  EXPECT_TRUE(ptu.connected());
  EXPECT_TRUE(ptu.CommandPan(ptu.StepsToRadians(300)));  // no cycle: its own timeout
  EXPECT_EQ(emu.pan_target_steps(), 300);

  clock.JumpTo(2001);  // fast again: read and command in one cycle
  ptu.BeginCycle();
  EXPECT_TRUE(ptu.ReadPan());
  EXPECT_TRUE(ptu.CommandPan(ptu.StepsToRadians(200)));
  ptu.EndCycle();
  EXPECT_EQ(emu.pan_target_steps(), 200);
  EXPECT_EQ(ptu.budget_skips(), 2);
  EXPECT_EQ(ptu.timeouts(), 0);
  EXPECT_EQ(ptu.reconnects(), 0);
}

// A reconnect's handshake (seven exchanges) on a unit that answers in more than half a
// cycle's timeout does one step per cycle and goes on in the next cycle where it stopped:
// a step not started for the cycle's time is no failure, so the driver neither closes the
// line nor waits for the (here one-minute) reconnect interval. Before, each cut-short
// handshake closed the line and cost a whole interval (the soak's 2 s PTU returns).
TEST(PtuDriverTest, AHandshakeCutShortByItsCycleGoesOnInTheNextCycle) {
  JumpClock clock;
  PtuEmulator emu(FaultyUnit(clock, FaultKind::kSlow, /*delay_s=*/0.25, /*seed=*/3));
  emu.Start();
  PtuDriverOptions o = DriverFor(emu.slave_path());
  o.timeout_ms = 400;
  o.reconnect_interval_ms = 60000;
  PtuDriver ptu(o);
  ptu.Connect();
  ASSERT_TRUE(ptu.CommandPan(ptu.StepsToRadians(100)));
  clock.JumpTo(1000);  // slow from now on
  ASSERT_TRUE(ptu.ReadPan());  // (once the emulator's thread has seen the fault begin)
  ptu.Close();  // as after a failure: the next call reconnects
  int cycles = 0;
  std::optional<double> pan;
  while (!pan && cycles < 12) {
    ptu.BeginCycle();
    pan = ptu.ReadPan();
    ptu.EndCycle();
    ++cycles;
    if (!pan && cycles < 7) {
      EXPECT_FALSE(ptu.connected()) << cycles;  // handshaking
    }
  }
  ASSERT_TRUE(pan) << "no answer in " << cycles << " cycles";
  EXPECT_NEAR(*pan, ptu.StepsToRadians(100), 1e-9);
  // One handshake step per cycle (the second would start with less than half the cycle's
  // time left), then the read: 7 + 1.
  EXPECT_EQ(cycles, 8);
  EXPECT_EQ(ptu.budget_skips(), 7);
  EXPECT_EQ(ptu.timeouts(), 0);
  EXPECT_EQ(ptu.reconnects(), 1);
  EXPECT_TRUE(ptu.connected());
  EXPECT_EQ(ptu.pan_min_steps(), -2000);  // the limits read by the resumed handshake
  EXPECT_EQ(ptu.pan_max_steps(), 2500);
}

// The retry interval counts from the unanswered command, not from its timeout: a unit
// that comes back is asked again one interval after it was last asked (here 0.6 s after
// the command, while only 0.35 s have passed since the 0.4 s timeout).
TEST(PtuDriverTest, ARetryCountsFromTheUnansweredCommandNotItsTimeout) {
  PtuEmulator emu;
  emu.Start();
  PtuDriverOptions o = DriverFor(emu.slave_path());
  o.timeout_ms = 400;
  o.reconnect_interval_ms = 600;
  PtuDriver ptu(o);
  ptu.Connect();
  emu.SetSilent(true);
  const auto asked = std::chrono::steady_clock::now();
  EXPECT_FALSE(ptu.ReadPan());
  EXPECT_EQ(ptu.timeouts(), 1);
  emu.SetSilent(false);
  EXPECT_FALSE(ptu.ReadPan());  // within the interval: fails fast
  EXPECT_EQ(ptu.timeouts(), 1);
  std::this_thread::sleep_until(asked + std::chrono::milliseconds(750));
  EXPECT_TRUE(ptu.ReadPan());
  EXPECT_EQ(ptu.reconnects(), 1);
}

// Each scheduled fault kind (fault_schedule.h) in turn: the unit stops answering usably
// during the fault, and the driver is back in use (the true pan read) once it is over.
TEST(PtuDriverTest, RecoversFromEachScheduledFaultKind) {
  const std::string link = (std::filesystem::temp_directory_path() /
                            ("lookout-ptu-fault-test-link-" + std::to_string(::getpid())))
                               .string();
  for (const FaultKind kind : kAllFaultKinds) {
    SCOPED_TRACE(ToString(kind));
    JumpClock clock;
    PtuEmulatorOptions eo = FaultyUnit(clock, kind, /*delay_s=*/0.3, /*seed=*/5);
    eo.link_path = link;
    PtuEmulator emu(eo);
    emu.Start();
    PtuDriverOptions o = DriverFor(link);
    o.timeout_ms = 100;
    o.pan_speed_steps = 2900;
    o.pan_acceleration_steps = 20000;
    PtuDriver ptu(o);
    ptu.Connect();
    ptu.SetPanSteps(300);
    ptu.Await(2000);
    clock.JumpTo(1000);  // the fault begins
    int failed = 0;
    for (int n = 0; n < 4; ++n) failed += !ptu.ReadPan();
    // Noise before a reply may leave it readable (the parser looks for '*' or '!').
    if (kind != FaultKind::kGarbage) {
      EXPECT_GT(failed, 0);
    }
    clock.JumpTo(2000);  // and ends
    std::optional<double> pan;
    for (int attempt = 0; attempt < 40 && !pan; ++attempt) {
      pan = ptu.ReadPan();
      if (!pan) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_TRUE(pan);
    EXPECT_NEAR(*pan, ptu.StepsToRadians(300), 1e-9);
    EXPECT_TRUE(ptu.CommandPan(ptu.StepsToRadians(-100)));
    EXPECT_EQ(emu.pan_target_steps(), -100);
    if (kind == FaultKind::kDisconnect || kind == FaultKind::kSilence || kind == FaultKind::kPartial) {
      EXPECT_GE(ptu.reconnects(), 1);
    }
    EXPECT_EQ(emu.faults_injected()[static_cast<size_t>(kind)], 1);
  }
}

}  // namespace
}  // namespace lookout::devices
