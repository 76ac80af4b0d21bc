#include "detect/devices/hokuyo_driver.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <thread>

#include "detect/devices/emulation/fault_schedule.h"
#include "detect/devices/emulation/hokuyo_emulator.h"
#include "tests/detect/devices/emulator_test_support.h"

namespace lookout::devices {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

HokuyoDriverOptions DriverFor(const std::string& device) {
  HokuyoDriverOptions o;
  o.device = device;
  o.timeout_ms = 200;
  o.reconnect_interval_ms = 50;
  return o;
}

// Scan k of a deterministic sequence: beam 0 carries k (1 m + k cm), the others are
// random from seed k, with invalid (NaN, 0) and no-return (inf, >= max_range) beams.
void MakeScan(int k, LaserScan* s) {
  s->start_angle = -135.0 * kDeg;
  s->angle_increment = 0.25 * kDeg;
  s->min_range = 0.1f;
  s->max_range = 30.0f;
  s->ranges.assign(1081, 0.0f);
  std::mt19937 rng(static_cast<unsigned>(k) + 1);
  std::uniform_real_distribution<float> r(0.2f, 29.0f);
  for (auto& v : s->ranges) v = r(rng);
  s->ranges[0] = 1.0f + 0.01f * static_cast<float>(k);
  for (size_t i = 7 + static_cast<size_t>(k % 5); i + 3 < s->ranges.size(); i += 97) {
    s->ranges[i] = std::numeric_limits<float>::quiet_NaN();
    s->ranges[i + 1] = std::numeric_limits<float>::infinity();
    s->ranges[i + 2] = 0.0f;
    s->ranges[i + 3] = 30.0f;
  }
}

// The emulator's source: scan k on the k-th call.
HokuyoEmulatorOptions Sequence(std::shared_ptr<int> next = std::make_shared<int>(0)) {
  HokuyoEmulatorOptions o;
  o.source = [next](double, LaserScan* s) {
    MakeScan((*next)++ % 1000, s);
    return true;
  };
  return o;
}

// Checks a received scan against MakeScan(k) for the k its beam 0 names; returns k.
int CheckScan(const LaserScan& got) {
  EXPECT_EQ(got.ranges.size(), 1081u);
  if (got.ranges.size() != 1081) return -1;
  const int k = static_cast<int>(std::lround((got.ranges[0] - 1.0) / 0.01));
  LaserScan want;
  MakeScan(k, &want);
  int bad = 0;
  for (size_t i = 0; i < want.ranges.size(); ++i) {
    const auto kind = want.Kind(i);
    const float g = got.ranges[i];
    if (kind == BeamKind::kInvalid) {
      bad += !std::isnan(g);
    } else if (kind == BeamKind::kNoReturn) {
      bad += !(std::isinf(g) && g > 0);
    } else {
      bad += !(std::fabs(g - want.ranges[i]) <= 0.001f);
    }
  }
  EXPECT_EQ(bad, 0) << "scan " << k;
  return k;
}

TEST(HokuyoDriverTest, ConnectsAndReadsParameters) {
  HokuyoEmulator emu;
  emu.Start();
  HokuyoDriver laser(DriverFor(emu.slave_path()));
  laser.Connect();
  EXPECT_TRUE(laser.connected());
  const auto& p = laser.parameters();
  EXPECT_EQ(p.model, "UTM-30LX");
  EXPECT_EQ(p.min_step, 0);
  EXPECT_EQ(p.max_step, 1080);
  EXPECT_EQ(p.front_step, 540);
  EXPECT_EQ(p.steps_per_turn, 1440);
  EXPECT_EQ(p.min_range_mm, 23);
  EXPECT_EQ(p.max_range_mm, 60000);
  EXPECT_EQ(p.scan_rpm, 2400);
  EXPECT_TRUE(emu.laser_on());
  EXPECT_TRUE(emu.streaming());
  LaserScan scan;
  ASSERT_TRUE(laser.ReadScan(&scan)) << laser.last_error();
  ASSERT_EQ(scan.ranges.size(), 1081u);
  EXPECT_NEAR(scan.start_angle, -135.0 * kDeg, 1e-12);
  EXPECT_NEAR(scan.angle_increment, 0.25 * kDeg, 1e-12);
  EXPECT_NEAR(scan.Angle(540), 0.0, 1e-12);
  EXPECT_FLOAT_EQ(scan.min_range, 0.023f);
  EXPECT_FLOAT_EQ(scan.max_range, 60.0f);
  EXPECT_FLOAT_EQ(scan.ranges[0], 1.0f);  // no source: 1000 + step mm
  EXPECT_FLOAT_EQ(scan.ranges[1080], 2.080f);
  EXPECT_GT(scan.timestamp, 0.0);
  laser.Close();
  EXPECT_FALSE(laser.connected());
}

TEST(HokuyoDriverTest, StreamedScansEqualTheSourceWithinOneMillimetre) {
  HokuyoEmulator emu(Sequence());
  emu.Start();
  HokuyoDriver laser(DriverFor(emu.slave_path()));
  laser.Connect();
  LaserScan scan;
  int last = -1;
  double last_stamp = 0;
  for (int n = 0; n < 12; ++n) {
    ASSERT_TRUE(laser.ReadScan(&scan)) << laser.last_error();
    const int k = CheckScan(scan);
    EXPECT_GT(k, last);  // in order (a slow host may drop some, never reorder)
    EXPECT_GE(scan.timestamp, last_stamp);
    last = k;
    last_stamp = scan.timestamp;
  }
  EXPECT_EQ(laser.stats().scans, 12);
  EXPECT_EQ(laser.stats().checksum_errors, 0);
  EXPECT_EQ(laser.stats().timeouts, 0);
}

TEST(HokuyoDriverTest, NewestOnlySkipsTheBacklogElseEveryScanInOrder) {
  for (const bool newest : {true, false}) {
    // Counts the scans the emulator made (its thread), so the test waits for them rather
    // than for a time.
    auto made = std::make_shared<std::atomic<int>>(0);
    HokuyoEmulatorOptions eo;
    eo.source = [made](double, LaserScan* s) {
      MakeScan(made->fetch_add(1) % 1000, s);
      return true;
    };
    HokuyoEmulator emu(eo);
    emu.Start();
    HokuyoDriverOptions o = DriverFor(emu.slave_path());
    o.newest_only = newest;
    HokuyoDriver laser(o);
    laser.Connect();
    LaserScan scan;
    ASSERT_TRUE(laser.ReadScan(&scan)) << laser.last_error();
    const int first = CheckScan(scan);
    // A slow caller: several scans (40 Hz) arrive meanwhile. Once the emulator has made
    // scan first + 5, scans first + 1 to first + 4 are on the line behind the one read.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (made->load() <= first + 5 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ASSERT_GT(made->load(), first + 5) << "the emulator stopped making scans";
    ASSERT_TRUE(laser.ReadScan(&scan)) << laser.last_error();
    const int second = CheckScan(scan);
    if (newest) {
      EXPECT_GT(laser.stats().stale, 0);
      EXPECT_GT(second, first + 1);
    } else {
      EXPECT_EQ(laser.stats().stale, 0);
      EXPECT_EQ(second, first + 1);
    }
    EXPECT_EQ(laser.stats().scans, 2);
  }
}

TEST(HokuyoDriverTest, ClusteredSubRange) {
  HokuyoEmulator emu(Sequence());
  emu.Start();
  HokuyoDriverOptions o = DriverFor(emu.slave_path());
  o.start_step = 100;
  o.end_step = 200;
  o.cluster = 3;
  HokuyoDriver laser(o);
  laser.Connect();
  LaserScan scan;
  ASSERT_TRUE(laser.ReadScan(&scan)) << laser.last_error();
  EXPECT_EQ(scan.ranges.size(), 34u);  // ceil(101 / 3)
  EXPECT_NEAR(scan.start_angle, (100 - 540) * 0.25 * kDeg, 1e-12);
  EXPECT_NEAR(scan.angle_increment, 0.75 * kDeg, 1e-12);
  // Steps outside the sensor's range are refused at connect.
  o.end_step = 1200;
  HokuyoDriver wide(o);
  EXPECT_THROW(wide.Connect(), HokuyoError);
}

TEST(HokuyoDriverTest, CorruptedScansAreSkippedAndCounted) {
  HokuyoEmulator emu(Sequence());
  emu.Start();
  HokuyoDriver laser(DriverFor(emu.slave_path()));
  laser.Connect();
  // One data line in 100 (a scan has 51): about every other scan carries a bad sum.
  emu.SetCorruptEvery(100);
  LaserScan scan;
  int got = 0;
  for (int n = 0; n < 8; ++n) got += laser.ReadScan(&scan) ? (CheckScan(scan), 1) : 0;
  EXPECT_EQ(got, 8) << laser.last_error();
  EXPECT_GT(laser.stats().checksum_errors, 0);
  EXPECT_EQ(laser.stats().timeouts, 0);
  EXPECT_TRUE(laser.connected());
  emu.SetCorruptEvery(0);
  // Clean again (scans already on the line may still carry a bad sum): every read works.
  for (int n = 0; n < 10; ++n) {
    ASSERT_TRUE(laser.ReadScan(&scan)) << laser.last_error();
    CheckScan(scan);
  }
}

TEST(HokuyoDriverTest, SilentSensorTimesOutAndFailsFastUntilRetry) {
  HokuyoEmulator emu(Sequence());
  emu.Start();
  // A retry interval long enough that the "within the interval" check below holds on a
  // loaded machine (a descheduled test thread must not reach the retry by accident).
  HokuyoDriverOptions o = DriverFor(emu.slave_path());
  o.reconnect_interval_ms = 400;
  HokuyoDriver laser(o);
  laser.Connect();
  LaserScan scan;
  ASSERT_TRUE(laser.ReadScan(&scan));
  emu.SetSilent(true);
  // Scans already on the line are still read; then the wait runs out.
  int buffered = 0;
  while (laser.ReadScan(&scan) && buffered < 100) ++buffered;
  EXPECT_LT(buffered, 100);
  EXPECT_EQ(laser.stats().timeouts, 1);
  EXPECT_FALSE(laser.connected());
  EXPECT_NE(laser.last_error().find("no scan"), std::string::npos) << laser.last_error();
  // Within the reconnect interval: no I/O, no new timeout.
  EXPECT_FALSE(laser.ReadScan(&scan));
  EXPECT_NE(laser.last_error().find("waiting to reconnect"), std::string::npos) << laser.last_error();
  EXPECT_EQ(laser.stats().timeouts, 1);
  // Sensor back: after the interval the driver reconnects by itself.
  emu.SetSilent(false);
  std::this_thread::sleep_for(std::chrono::milliseconds(450));
  ASSERT_TRUE(laser.ReadScan(&scan)) << laser.last_error();
  CheckScan(scan);
  EXPECT_EQ(laser.stats().reconnects, 1);
}

TEST(HokuyoDriverTest, ReconnectsAfterEmulatorRestart) {
  const std::string link = (std::filesystem::temp_directory_path() /
                            ("lookout-hokuyo-driver-test-link-" + std::to_string(::getpid())))
                               .string();
  auto next = std::make_shared<int>(0);
  HokuyoEmulatorOptions eo = Sequence(next);
  eo.link_path = link;
  auto emu = std::make_unique<HokuyoEmulator>(eo);
  emu->Start();
  HokuyoDriver laser(DriverFor(link));
  laser.Connect();
  LaserScan scan;
  ASSERT_TRUE(laser.ReadScan(&scan));
  emu.reset();  // the sensor goes away (its terminal closes)
  int buffered = 0;
  while (laser.ReadScan(&scan) && buffered < 100) ++buffered;
  EXPECT_LT(buffered, 100);
  EXPECT_FALSE(laser.connected());
  emu = std::make_unique<HokuyoEmulator>(eo);  // a new terminal behind the same link
  emu->Start();
  bool ok = false;
  for (int attempt = 0; attempt < 20 && !ok; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    ok = laser.ReadScan(&scan);
  }
  ASSERT_TRUE(ok) << laser.last_error();
  CheckScan(scan);
  EXPECT_GE(laser.stats().reconnects, 1);
  EXPECT_TRUE(emu->streaming());  // the driver restarted MD on the fresh sensor
}

// Each scheduled fault kind (fault_schedule.h) in turn: the driver notices it (the kind's
// mark in the stats) and reads good scans again once the fault is over.
TEST(HokuyoDriverTest, RecoversFromEachScheduledFaultKind) {
  const std::string link = (std::filesystem::temp_directory_path() /
                            ("lookout-hokuyo-fault-test-link-" + std::to_string(::getpid())))
                               .string();
  for (const FaultKind kind : kAllFaultKinds) {
    SCOPED_TRACE(ToString(kind));
    FaultScheduleOptions fo;
    fo.faults = {{1000, 1000, kind, FaultDevice::kLaser, /*delay_s=*/0.4, /*seed=*/3}};
    JumpClock clock;
    HokuyoEmulatorOptions eo = Sequence();
    eo.link_path = link;
    eo.clock = clock.fn();
    eo.faults = std::make_shared<const FaultSchedule>(fo);
    HokuyoEmulator emu(eo);
    emu.Start();
    HokuyoDriverOptions o = DriverFor(link);
    o.timeout_ms = 100;
    HokuyoDriver laser(o);
    LaserScan scan;
    ASSERT_TRUE(laser.ReadScan(&scan)) << laser.last_error();
    clock.JumpTo(1000);  // the fault begins
    int failed = 0;
    for (int n = 0; n < 6; ++n) failed += !laser.ReadScan(&scan);
    if (kind != FaultKind::kGarbage) {
      EXPECT_GT(failed, 0);  // noise before a scan may miss it
    }
    clock.JumpTo(2000);  // and ends
    bool ok = false;
    for (int attempt = 0; attempt < 40 && !ok; ++attempt) {
      ok = laser.ReadScan(&scan);
      if (!ok) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_TRUE(ok) << laser.last_error();
    CheckScan(scan);
    const HokuyoStats& st = laser.stats();
    switch (kind) {
      case FaultKind::kChecksum: EXPECT_GT(st.checksum_errors, 0); break;
      case FaultKind::kDisconnect: EXPECT_GE(st.reconnects, 1); break;
      case FaultKind::kGarbage: break;
      default: EXPECT_GT(st.timeouts, 0); break;
    }
    EXPECT_EQ(emu.faults_injected()[static_cast<size_t>(kind)], 1);
  }
}

TEST(HokuyoDriverTest, MissingDeviceFailsWithItsName) {
  HokuyoDriver laser(DriverFor("/nonexistent/hokuyo"));
  try {
    laser.Connect();
    FAIL();
  } catch (const HokuyoTimeout& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hokuyo"), std::string::npos);
  }
  LaserScan scan;
  EXPECT_FALSE(laser.ReadScan(&scan));
  EXPECT_NE(laser.last_error().find("/nonexistent/hokuyo"), std::string::npos);
  EXPECT_THROW(HokuyoDriver{DriverFor("")}, std::invalid_argument);
  HokuyoDriverOptions bad = DriverFor("/dev/null");
  bad.cluster = 0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = DriverFor("/dev/null");
  bad.start_step = 500;
  bad.end_step = 400;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::devices
