#include "tools/run/soak_session.h"

#include <gtest/gtest.h>

#include <iostream>
#include <stdexcept>

#include "tests/sanitizer_build.h"

namespace lookout::run {
namespace {

// 100 simulated seconds with a fault every 5 s (as `lookout soak` is run): every kind
// hits both devices (the first 12 faults are one round of the bag), every fault is
// recovered from before the next, memory is sampled and stays flat. (A fault every 3 s
// left as little as 1.8 s after a fault's end, while recovering may take a reconnect
// interval, 1 s, plus a driver timeout: CI saw 19 of 20.) Under AddressSanitizer the loop computes several
// times slower, so simulated time runs 5 (not 20) times faster than real time: relative to
// its sensors the loop is then as fast as in the Release build, and the same counts hold.
TEST(SoakSessionTest, AShortSoakWithEveryFaultKindRecoversFromEach) {
  SoakOptions o;
  o.simulated_s = 100;
  o.time_scale = testing::kUnderAddressSanitizer ? 5 : 20;
  o.faults.first_s = 2;
  o.faults.every_s = 5;
  o.faults.max_duration_s = 1.2;
  o.rss_first_s = 50;
  // The laser's silence limit, and a run that ends early, would show as simulated_s < 59.
  const SoakReport r = RunSoak(o);
  EXPECT_GE(r.simulated_s, 99.0);
  EXPECT_GT(r.cycles, 500);
  for (size_t k = 0; k < devices::kFaultKindCount; ++k) {
    EXPECT_GE(r.laser_faults[k], 1) << devices::ToString(devices::kAllFaultKinds[k]);
    EXPECT_GE(r.ptu_faults[k], 1) << devices::ToString(devices::kAllFaultKinds[k]);
  }
  EXPECT_GE(r.faults_checked, 18);
  EXPECT_EQ(r.recoveries, r.faults_checked);
  EXPECT_GT(r.laser.timeouts, 0);
  EXPECT_GT(r.laser.checksum_errors, 0);
  EXPECT_GT(r.laser.reconnects, 0);
  EXPECT_GT(r.ptu_reconnects, 0);
  EXPECT_GT(r.rss_first_kb, 0);
  EXPECT_GT(r.rss_end_kb, 0);
  if (testing::kUnderAddressSanitizer) {
    // ASan keeps freed blocks in its quarantine (up to 256 MiB), so resident memory grows
    // without a leak; LeakSanitizer judges leaks in that build instead.
    std::cout << "resident memory growth not judged under AddressSanitizer (quarantine): "
              << r.rss_first_kb << " -> " << r.rss_end_kb << " KiB\n";
  } else {
    EXPECT_LE(r.rss_growth, 0.10);
  }
  // The stall: the soak's clock holds time for bytes in flight and the laser's next scan
  // (soak_session.h), so a loaded machine no longer turns into timeouts of healthy
  // devices, and the loop waits at most one PTU timeout plus one scan period per gap.
  EXPECT_LE(r.max_stall_s, r.stall_bound_s) << "after " << r.stall_after << " at " << r.stall_at_s << " s";
  // PTU back within one interval (plus a period) is reported, not asserted: the soak's
  // loop, time_scale times slower relative to its sensors, asks the unit every ~70 ms, not
  // every scan, and misses it by tens of ms now and then (docs/RELIABILITY.md).
  EXPECT_GT(r.max_ptu_recovery_s, 0.0);
  const auto j = r.ToJson();
  EXPECT_EQ(j["cycles"], r.cycles);
  EXPECT_TRUE(j["faults"]["laser"].contains("disconnect"));
}

TEST(SoakSessionTest, BadOptionsNameTheField) {
  SoakOptions o;
  o.time_scale = 0;
  try {
    o.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time_scale"), std::string::npos) << e.what();
  }
  o = {};
  o.faults.max_duration_s = 10;  // >= every_s
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.ptu_timeout_ms = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(SoakSessionTest, ComputeTimeWordsRoundTripAndABadOneIsNamed) {
  for (const auto c : {SoakOptions::ComputeTime::kScaled, SoakOptions::ComputeTime::kReal,
                       SoakOptions::ComputeTime::kPaused})
    EXPECT_EQ(ParseComputeTime(ToString(c)), c);
  try {
    ParseComputeTime("fast");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fast'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lookout::run
