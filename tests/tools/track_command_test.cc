// `lookout track` on ROS bags with odometry: bags written by Debian's rosbag
// (python3-rosbag, through tests/tools/carmen_to_bag.py) from a shared log of a moving
// robot give the same moving objects as the CARMEN export of the same scans and poses.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

std::vector<nlohmann::json> Lines(const std::filesystem::path& path) {
  std::vector<nlohmann::json> out;
  std::istringstream in(ReadFile(path));
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

// Runs `command` in a shell; its exit status and output.
testing::CommandResult Shell(const std::string& command) {
  testing::CommandResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Debian's Python (where python3-rosbag installs), else the python3 on PATH.
std::string Python() { return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

// Scan by scan: the same laser pose, the same objects (ids, cells, centroids).
void ExpectSameObjects(const std::vector<nlohmann::json>& a, const std::vector<nlohmann::json>& b,
                       const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t k = 0; k < a.size(); ++k) {
    for (int i = 0; i < 3; ++i)
      ASSERT_NEAR(a[k]["laser"][i].get<double>(), b[k]["laser"][i].get<double>(), 1e-9) << what << " scan " << k;
    const auto& oa = a[k]["objects"];
    const auto& ob = b[k]["objects"];
    ASSERT_EQ(oa.size(), ob.size()) << what << " scan " << k << ": " << oa.dump() << " vs " << ob.dump();
    for (size_t i = 0; i < oa.size(); ++i) {
      EXPECT_EQ(oa[i]["id"], ob[i]["id"]) << what << " scan " << k;
      EXPECT_EQ(oa[i]["cells"], ob[i]["cells"]) << what << " scan " << k;
      EXPECT_NEAR(oa[i]["x"].get<double>(), ob[i]["x"].get<double>(), 1e-6) << what << " scan " << k;
      EXPECT_NEAR(oa[i]["y"].get<double>(), ob[i]["y"].get<double>(), 1e-6) << what << " scan " << k;
    }
  }
}

TEST(TrackCommandTest, BagWithOdometryGivesTheMovingObjectsOfItsCarmenExport) {
  LOOKOUT_REQUIRE_DATA("laser/freiburg_robotmapping_csail/csail.log");
  const auto dir = testing::ScratchDir("bag");
  const auto script = std::filesystem::path(LOOKOUT_SOURCE_DIR) / "tests" / "tools" / "carmen_to_bag.py";
  // 250 scans of a robot driving through CSAIL, the laser mounted off the base's centre.
  const auto made = Shell(Python() + " '" + script.string() + "' '" +
                          (testing::DataRoot() / "laser/freiburg_robotmapping_csail/csail.log").string() + "' '" +
                          dir.string() + "' --max-scans 250 --mount 0.12,-0.03,0.05");
  if (made.exit_code == 3) GTEST_SKIP() << "python3-rosbag missing (scripts/setup.sh installs it): " << made.output;
  ASSERT_EQ(made.exit_code, 0) << made.output;

  std::vector<nlohmann::json> lines[4];
  std::string reports[4];
  const char* inputs[4] = {"carmen.log", "odom.bag", "tf.bag", "odom.bag"};
  for (int i = 0; i < 4; ++i) {
    const auto out = dir / ("objects" + std::to_string(i) + ".jsonl");
    const auto r = testing::RunLookout("track --log '" + (dir / inputs[i]).string() + "' --jsonl '" + out.string() +
                                       "' --resolution 0.05 --width 100 --height 100 --no-track-motion" +  // csail's ghosts are the objects compared
                                       (i == 3 ? " --pose-source none" : ""));
    ASSERT_EQ(r.exit_code, 0) << inputs[i] << ": " << r.output;
    reports[i] = r.output;
    lines[i] = Lines(out);
  }
  ASSERT_EQ(lines[0].size(), 250u);
  size_t objects = 0;
  for (const auto& l : lines[0]) objects += l["objects"].size();
  EXPECT_GT(objects, 50u) << "too few moving objects for the comparison to say anything";
  EXPECT_NE(reports[1].find("poses from /odom (nav_msgs/Odometry), mount from tf base_link -> laser"), std::string::npos)
      << reports[1];
  EXPECT_NE(reports[2].find("poses from /tf odom -> base_link, mount from tf base_link -> laser"), std::string::npos)
      << reports[2];
  ExpectSameObjects(lines[1], lines[0], "odom.bag vs carmen.log");
  ExpectSameObjects(lines[2], lines[0], "tf.bag vs carmen.log");
  // Without the poses the robot stands at the origin: other laser poses, other objects.
  ASSERT_EQ(lines[3].size(), 250u);
  EXPECT_NEAR(lines[3][200]["laser"][0].get<double>(), 0.12, 1e-9);
  size_t differ = 0;
  for (size_t k = 0; k < 250; ++k) differ += lines[3][k]["objects"].dump() != lines[0][k]["objects"].dump();
  EXPECT_GT(differ, 25u);
}

}  // namespace
}  // namespace lookout
