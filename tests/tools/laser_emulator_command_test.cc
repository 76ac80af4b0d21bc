// `lookout laser-emulator` end to end: the program serves simulated scans on a
// pseudo-terminal and HokuyoDriver reads them.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "detect/devices/hokuyo_driver.h"
#include "tests/test_support.h"

namespace lookout::devices {
namespace {

TEST(LaserEmulatorCommandTest, UsageErrorsExitWithTwo) {
  EXPECT_EQ(testing::RunLookout("laser-emulator --scenario nowhere").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("laser-emulator --duration -1").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("laser-emulator --bogus").exit_code, 2);
  const auto help = testing::RunLookout("laser-emulator --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--scenario"), std::string::npos) << help.output;
}

TEST(LaserEmulatorCommandTest, ServesSimulatedScansToTheDriver) {
  const auto dir = testing::ScratchDir("laser-emulator");
  const auto path_file = dir / "pty";
  // In the background, bounded by --duration; the shell prints its pid.
  const auto started = testing::RunLookout(
      "laser-emulator --scenario static --seed 3 --duration 10 --path-file '" +
      path_file.string() + "' > '" + (dir / "log").string() + "' 2>&1 & echo $!");
  const pid_t pid = static_cast<pid_t>(std::stol(started.output));
  ASSERT_GT(pid, 0) << started.output;
  std::string device;
  for (int i = 0; i < 200 && device.empty(); ++i) {
    std::ifstream in(path_file);
    std::getline(in, device);
    if (device.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  ASSERT_FALSE(device.empty()) << "no pseudo-terminal path written";
  HokuyoDriverOptions o;
  o.device = device;
  o.timeout_ms = 500;
  HokuyoDriver laser(o);
  laser.Connect();
  LaserScan scan;
  for (int n = 0; n < 5; ++n) {
    ASSERT_TRUE(laser.ReadScan(&scan)) << laser.last_error();
    ASSERT_EQ(scan.ranges.size(), 1081u);
    int hits = 0;
    for (size_t i = 0; i < scan.ranges.size(); ++i) hits += scan.Kind(i) == BeamKind::kHit;
    EXPECT_GT(hits, 500);  // the static scenario's walls are mostly within range
  }
  EXPECT_NEAR(scan.start_angle, -135.0 * M_PI / 180.0, 1e-9);
  laser.Close();
  ::kill(pid, SIGTERM);  // the emulator we started; it stops on SIGTERM
}

}  // namespace
}  // namespace lookout::devices
