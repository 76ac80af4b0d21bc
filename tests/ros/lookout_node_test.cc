// lookout_node end to end on a real ROS 1 master: roscore, the node, `rosbag play` of a
// bag this test writes (the simulated moving scenario: the robot drives, people walk;
// `lookout sim`, then tests/tools/carmen_to_bag.py with Debian's rosbag: /scan, /odom,
// /tf_static) and ros/scripts/record_topics.py listening to what the node publishes.
// Skips in one line when the node was not built (no ROS at configure time) or rosbag /
// rospy are missing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/atomic_file.h"
#include "datasets/laser_ground_truth.h"
#include "datasets/laser_log_reader.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

namespace fs = std::filesystem;

// Its own group: roscore's children end with it.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  return testing::SpawnProcess(args, log, /*own_group=*/true);
}

// SIGINT to the process group, then SIGKILL after timeout_s.
int Stop(pid_t pid, double timeout_s) {
  if (pid <= 0) return -1;
  ::kill(-pid, SIGINT);
  const int code = testing::WaitForExit(pid, timeout_s);
  ::kill(-pid, SIGKILL);
  return code;
}

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

std::string ReadOr(const fs::path& p) {
  try {
    return ReadFile(p);
  } catch (...) {
    return "";
  }
}

TEST(LookoutNodeTest, PublishesMovingObjectsAndPanCommandsDuringABagReplay) {
  if (std::string(LOOKOUT_NODE_BINARY).empty())
    GTEST_SKIP() << "ROS 1 not found when the build was configured: lookout_node not built (scripts/setup.sh)";
  for (const char* tool : {"roscore", "rosbag"})
    if (Shell(std::string("command -v ") + tool + " >/dev/null") != 0)
      GTEST_SKIP() << tool << " not installed (python3-roslaunch, python3-rosbag; scripts/setup.sh)";
  if (Shell(Python() + " -c 'import rospy, geometry_msgs.msg, nav_msgs.msg, sensor_msgs.msg, std_msgs.msg, "
                       "visualization_msgs.msg' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "rospy or the ROS message modules missing (python3-rospy, python3-*-msgs; scripts/setup.sh)";
  const auto dir = testing::ScratchDir("ros");
  const fs::path src(LOOKOUT_SOURCE_DIR);
  // 12 s of the moving scenario, as a bag with odometry and the laser mount on tf.
  ASSERT_EQ(testing::RunLookout("sim --scenario moving --duration 12 --plain --out '" + dir.string() + "'").exit_code, 0);
  const int made = Shell(Python() + " '" + (src / "tests/tools/carmen_to_bag.py").string() + "' '" +
                         (dir / "moving.robotlaser1.log").string() + "' '" + dir.string() +
                         "' --mount 0.1,0,0 > '" + (dir / "bag.log").string() + "' 2>&1");
  if (made == 3) GTEST_SKIP() << "python3-rosbag missing: " << ReadOr(dir / "bag.log");
  ASSERT_EQ(made, 0) << ReadOr(dir / "bag.log");

  // A master of our own on a port of our own; logs in the scratch folder.
  const int port = 20000 + ::getpid() % 20000;
  ::setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + std::to_string(port)).c_str(), 1);
  ::setenv("ROS_HOME", dir.c_str(), 1);
  ::setenv("ROS_LOG_DIR", dir.c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  const pid_t core = Spawn({"roscore", "-p", std::to_string(port)}, dir / "roscore.log");
  ASSERT_GT(core, 0);
  bool up = false;
  for (int i = 0; i < 150 && !up; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    up = Shell("rosparam get /rosdistro >/dev/null 2>&1") == 0;
  }
  if (!up) {
    Stop(core, 5);
    FAIL() << "roscore did not come up: " << ReadOr(dir / "roscore.log");
  }
  WriteFileAtomically(dir / "robot.yml", "camera: {source: none}\ndetector: {peer: none}\n");
  // Issue 19's keys as private parameters too: the leg classifier and the person-likeness
  // target choice (the simulated walkers are the only moving objects, so the targets stay
  // on people either way).
  const pid_t node = Spawn({LOOKOUT_NODE_BINARY, "_config:=" + (dir / "robot.yml").string(),
                            "_pointing/rule:=predictive", "_grid_every_s:=0.5",
                            "_laser/leg_model:=" + (src / "models/legs_v1.lkleg").string(),
                            "_pointing/target_choice:=person"},
                           dir / "node.log");
  const pid_t recorder = Spawn({Python(), (src / "ros/scripts/record_topics.py").string(),
                                (dir / "topics.jsonl").string(), "25"},
                               dir / "recorder.log");
  std::this_thread::sleep_for(std::chrono::seconds(3));  // subscriptions connect
  const pid_t play = Spawn({"rosbag", "play", "--quiet", (dir / "odom.bag").string()}, dir / "play.log");
  const int played = testing::WaitForExit(play, 60);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  Stop(recorder, 5);
  const int node_code = Stop(node, 10);
  Stop(core, 10);
  const std::string node_log = ReadOr(dir / "node.log");
  ASSERT_EQ(played, 0) << ReadOr(dir / "play.log");
  EXPECT_EQ(node_code, 0) << node_log;

  // What was published, against the simulation's ground truth.
  // The export of the bag's scans (carmen_to_bag.py): their stamps, in scan order.
  const datasets::LaserLog log = datasets::ReadLaserLog(dir / "carmen.log");
  ASSERT_EQ(log.scans.size(), 480u);
  const datasets::GroundTruth gt = datasets::ReadGroundTruthCsv(dir / "moving.gt.csv");
  std::map<long, int64_t> scan_of_ms;  // stamp [ms] -> scan index
  for (size_t k = 0; k < log.scans.size(); ++k) scan_of_ms[std::lround(log.scans[k].timestamp * 1000)] = int64_t(k);
  const double t_end = log.scans.back().timestamp;
  std::istringstream in(ReadOr(dir / "topics.jsonl"));
  std::string line;
  int tracks_msgs = 0, poses = 0, near_person = 0, commands = 0, grids = 0, targets = 0, targets_near = 0;
  std::set<long> command_values;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    const std::string topic = j["topic"];
    const double stamp = j["stamp"];
    auto truth_near = [&](double x, double y) {
      const auto s = scan_of_ms.find(std::lround(stamp * 1000));
      if (s == scan_of_ms.end()) return false;
      const auto it = gt.by_scan.find(s->second);
      if (it == gt.by_scan.end()) return false;
      for (const auto& p : it->second)
        if (std::hypot(p.position.x() - x, p.position.y() - y) < 1.0) return true;
      return false;
    };
    if (topic != "target_is_person") {
      EXPECT_LE(stamp, t_end + 1e-6) << line.substr(0, 200);
    }
    if (topic == "tracks") {
      ++tracks_msgs;
      for (const auto& p : j["poses"]) {
        ++poses;
        near_person += truth_near(p[0], p[1]);
      }
    } else if (topic == "pan_command") {
      ++commands;
      const double pan = j["position"][0];
      EXPECT_TRUE(std::isfinite(pan));
      EXPECT_LE(std::abs(pan), 2.8) << "beyond the PTU-D46's pan range";
      EXPECT_EQ(j["name"][0], "ptu_pan");
      command_values.insert(std::lround(pan * 100));
    } else if (topic == "grid") {
      ++grids;
      EXPECT_EQ(j["width"], 200);
      int occupied = 0;
      for (int v : j["data"]) occupied += v == 100;
      EXPECT_GT(occupied, 20) << "no walls in the published grid";
    } else if (topic == "target") {
      ++targets;
      targets_near += truth_near(j["x"], j["y"]);
    }
  }
  // 12 s at 40 Hz: most cycles published (a loaded host may drop some scans).
  EXPECT_GT(tracks_msgs, 200) << node_log;
  EXPECT_GT(poses, 100) << "no moving objects published";
  EXPECT_GT(near_person, poses * 0.7) << "moving objects far from the simulated people";
  EXPECT_GT(targets, 100);
  EXPECT_GT(targets_near, targets * 0.8) << "targets far from the simulated people";
  EXPECT_GT(commands, 5) << "no pan commands published";
  EXPECT_GT(command_values.size(), 3u) << "the pan commands never change";
  EXPECT_GE(grids, 5);
}

}  // namespace
}  // namespace lookout
