// `lookout track` on ROS bags with odometry: bags written by Debian's rosbag
// (python3-rosbag, through tests/tools/carmen_to_bag.py) from a shared log of a moving
// robot give the same moving objects as the CARMEN export of the same scans and poses.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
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

// Copies a ROBOTLASER1 log line by line, each ROBOTLASER1 line's fields passed through
// `edit` first (ROBOTLASER1 type start_angle fov resolution max_range accuracy
// remission_mode n r1..rn n_rem rem... laser_x laser_y laser_theta robot_x robot_y
// robot_theta ...).
void RewriteScans(const std::filesystem::path& from, const std::filesystem::path& to,
                  const std::function<void(std::vector<std::string>&)>& edit) {
  std::istringstream in(ReadFile(from));
  std::ofstream out(to);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::vector<std::string> t;
    for (std::string w; f >> w;) t.push_back(w);
    if (!t.empty() && t[0] == "ROBOTLASER1") edit(t);
    for (size_t i = 0; i < t.size(); ++i) out << (i ? " " : "") << t[i];
    out << "\n";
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


// A log without odometry (a sensor carried, a bag without poses): 10 s of the simulated loop
// scenario with every pose written as the origin. The robot drives, so the grid smears and
// its walls turn into moving objects; with the matcher's motion filter off
// (--match-min-translation 0 --match-min-rotation 0) every scan is matched against the map,
// seeded by the last corrected pose, and the ghosts go.
TEST(TrackCommandTest, ALogWithoutOdometryIsMatchedScanByScanWhenAsked) {
  const auto dir = testing::ScratchDir("no_odometry");
  const auto sim = testing::RunLookout("sim --scenario loop --duration 10 --plain --out '" + dir.string() + "'");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  int scans = 0;
  RewriteScans(dir / "loop.robotlaser1.log", dir / "still.log", [&](std::vector<std::string>& t) {
    const size_t n = std::stoul(t[8]), rem = std::stoul(t[9 + n]);
    for (size_t i = 10 + n + rem; i < 16 + n + rem; ++i) t[i] = "0";  // the six pose fields
    ++scans;
  });
  ASSERT_EQ(scans, 400);
  const auto run = [&](const std::string& flags) {
    const auto json = dir / "track.json";
    const auto r = testing::RunLookout("track --log '" + (dir / "still.log").string() + "' --json '" + json.string() +
                                       "' --resolution 0.03 --max-range 15 " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(ReadFile(json));
  };
  const auto plain = run("");
  const auto matched = run("--match-min-translation 0 --match-min-rotation 0");
  EXPECT_EQ(plain["matched_scans"].get<int>(), 0);
  EXPECT_GE(matched["matched_scans"].get<int>(), 390);
  EXPECT_GT(plain["objects_per_scan"].get<double>(), 1.0) << "the smeared walls";
  EXPECT_LT(matched["objects_per_scan"].get<double>(), 0.5 * plain["objects_per_scan"].get<double>());
}

// A robot's own body at the edge of its laser's field (returns 0.5 m away at 115-134
// degrees, as negative_2.bag's left laser sees its robot) moves with the sensor.
// `--estimate-self-mask` finds a box around it from the log of the robot driving, and
// `--self-box` with that box drops those returns before the grid: no object is left within
// 1 m of the laser, and the moving objects are about those of the log without the body.
TEST(TrackCommandTest, TheRobotsOwnBodyIsFoundAndDroppedBySelfBoxes) {
  const auto dir = testing::ScratchDir("self_box");
  const auto sim = testing::RunLookout("sim --scenario loop --duration 10 --plain --out '" + dir.string() + "'");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  int body_beams = 0;
  RewriteScans(dir / "loop.robotlaser1.log", dir / "body.log", [&](std::vector<std::string>& t) {
    const double start = std::stod(t[2]), res = std::stod(t[4]);
    const size_t n = std::stoul(t[8]);
    for (size_t i = 0; i < n; ++i) {
      const double deg = (start + res * static_cast<double>(i)) * 180 / M_PI;
      if (deg >= 115 && deg <= 134) t[9 + i] = "0.5", ++body_beams;
    }
  });
  ASSERT_GT(body_beams, 400 * 15);
  const auto run = [&](const std::string& log, const std::string& flags) {
    const auto json = dir / "track.json";
    const auto lines = dir / "track.jsonl";
    const auto r = testing::RunLookout("track --log '" + (dir / log).string() + "' --json '" + json.string() +
                                       "' --jsonl '" + lines.string() + "' --resolution 0.03 --max-range 15 " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    int near = 0;  // objects within 1 m of the laser
    for (const auto& l : Lines(lines))
      for (const auto& o : l["objects"])
        near += std::hypot(o["x"].get<double>() - l["laser"][0].get<double>(),
                           o["y"].get<double>() - l["laser"][1].get<double>()) < 1.0;
    auto j = nlohmann::json::parse(ReadFile(json));
    j["near"] = near;
    return std::pair{j, r.output};
  };
  const auto [clean, clean_out] = run("loop.robotlaser1.log", "");
  const auto [body, body_out] = run("body.log", "--estimate-self-mask");
  ASSERT_TRUE(body.contains("self_mask")) << body_out;
  EXPECT_GT(body["self_mask"]["moving_scans"].get<int>(), 150);  // a 2 cm step each
  const auto& boxes = body["self_mask"]["boxes"];
  ASSERT_EQ(boxes.size(), 1u) << boxes.dump();
  const auto b = boxes[0].get<std::vector<double>>();
  for (double deg : {115.0, 125.0, 134.0}) {  // the body's ends and middle lie in the box
    const double x = 0.5 * std::cos(deg * M_PI / 180), y = 0.5 * std::sin(deg * M_PI / 180);
    EXPECT_TRUE(x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3]) << deg << " deg: " << boxes.dump();
  }
  EXPECT_LT(b[2] - b[0], 0.4);
  EXPECT_LT(b[3] - b[1], 0.4);
  char flag[128];
  std::snprintf(flag, sizeof flag, "--self-box %g,%g,%g,%g", b[0], b[1], b[2], b[3]);
  EXPECT_NE(body_out.find(flag), std::string::npos) << body_out;
  const auto [filtered, filtered_out] = run("body.log", flag);
  EXPECT_GE(filtered["self_filtered_returns_per_scan"].get<double>(), body_beams / 400.0) << filtered_out;
  EXPECT_EQ(filtered["options"]["self_boxes"].size(), 1u);
  EXPECT_EQ(filtered["near"].get<int>(), 0) << filtered_out;
  EXPECT_EQ(clean["near"].get<int>(), 0);
  EXPECT_NEAR(filtered["objects_per_scan"].get<double>(), clean["objects_per_scan"].get<double>(), 0.15) << filtered_out;
  EXPECT_EQ(clean["self_filtered_returns_per_scan"].get<double>(), 0.0);
  // A bad box names the flag.
  const auto bad = testing::RunLookout("track --log '" + (dir / "body.log").string() + "' --self-box 0,0,1");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("--self-box: '0,0,1' is not x0,y0,x1,y1"), std::string::npos) << bad.output;
}

// With --leg-model, track counts the moving objects whose person score (the leg
// classifier's best segment on them) reaches the model's decision threshold. The model was
// trained on other logs and another laser (leg_tracker's bags). robotdata1.log, where a person
// walks ahead of the robot through most of the log (docs/GRID.md), reads most of its objects
// person-like; csail.log, a building where almost nothing moves, few: its objects are ghosts.
TEST(TrackCommandTest, PersonLikeObjectsTellAWalkerFromGhosts) {
  LOOKOUT_REQUIRE_DATA("laser/cmu_wean_hall/robotdata1.log");
  LOOKOUT_REQUIRE_DATA("laser/freiburg_robotmapping_csail/csail.log");
  const auto dir = testing::ScratchDir("person_like");
  const std::string model = (std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "legs_v1.lkleg").string();
  const auto run = [&](const std::string& log, const std::string& flags) {
    const auto json = dir / "track.json";
    const auto lines = dir / "track.jsonl";
    const auto r = testing::RunLookout("track --log '" + (testing::DataRoot() / "laser" / log).string() +
                                       "' --json '" + json.string() + "' --jsonl '" + lines.string() +
                                       "' --max-range 15 --resolution 0.03 --neighbour-radius 1 --track-gate 0.25 " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    int person_like = 0, scans = 0;
    for (const auto& l : Lines(lines)) {
      ++scans;
      for (const auto& o : l["objects"]) person_like += o["person_score"].is_number() && o["person_score"].get<double>() >= 0.0;
    }
    auto j = nlohmann::json::parse(ReadFile(json));
    j["counted"] = scans ? static_cast<double>(person_like) / scans : -1.0;
    return j;
  };
  const auto walker = run("cmu_wean_hall/robotdata1.log", "--leg-model '" + model + "' --no-legs");
  const auto ghosts = run("freiburg_robotmapping_csail/csail.log", "--leg-model '" + model + "' --no-legs");
  ASSERT_TRUE(walker.contains("person_like_objects_per_scan")) << walker.dump();
  // legs_v1's decision threshold is 0: the figure is the objects the per-scan lines score >= 0.
  EXPECT_DOUBLE_EQ(walker["person_like_objects_per_scan"].get<double>(), walker["counted"].get<double>());
  EXPECT_DOUBLE_EQ(ghosts["person_like_objects_per_scan"].get<double>(), ghosts["counted"].get<double>());
  EXPECT_GE(walker["person_like_objects_per_scan"].get<double>(), 0.5);
  EXPECT_GE(walker["person_like_objects_per_scan"].get<double>(), 0.5 * walker["objects_per_scan"].get<double>());
  EXPECT_LE(ghosts["person_like_objects_per_scan"].get<double>(), 0.1);
  EXPECT_LE(ghosts["person_like_objects_per_scan"].get<double>(), 0.3 * ghosts["objects_per_scan"].get<double>());
  // Without a model there is no such figure (not a zero that reads as "no person").
  EXPECT_FALSE(run("freiburg_robotmapping_csail/csail.log", "").contains("person_like_objects_per_scan"));
}

// --gt-min-speed scores only the people moving at least that fast, as the held-out
// protocol counts them. The simulated log's CSV gives each walker's speed; one walker is
// relabelled as slow (0.1 m/s): its labels are then not scored, and the true positives and
// misses lose exactly its labels. Without the speed_mps column the speeds are estimated
// from each person_id's labels, and a CSV whose ids do not persist is refused.
TEST(TrackCommandTest, OnlyPeopleMovingFastEnoughAreScoredWithGtMinSpeed) {
  const auto dir = testing::ScratchDir("min_speed");
  const auto sim = testing::RunLookout("sim --scenario static --duration 10 --plain --out '" + dir.string() + "'");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  // scan_index,stamp,person_id,x_odom,y_odom,x_laser,y_laser,speed_mps,beams
  std::istringstream in(ReadFile(dir / "static.gt.csv"));
  std::ostringstream slow, no_speed, legs;
  std::string line;
  int64_t slow_rows = 0, first_id = -1;
  for (bool header = true; std::getline(in, line); header = false) {
    std::vector<std::string> f;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    ASSERT_EQ(f.size(), 9u) << line;
    if (!header && first_id < 0) first_id = std::stoll(f[2]);
    if (!header && std::stoll(f[2]) == first_id) f[7] = "0.1", ++slow_rows;
    for (size_t i = 0; i < f.size(); ++i) slow << (i ? "," : "") << f[i];
    for (size_t i = 0; i < 7; ++i) no_speed << (i ? "," : "") << f[i];
    legs << (header ? "scan_index,leg_index,x_odom,y_odom" : f[0] + "," + f[2] + "," + f[3] + "," + f[4]);
    slow << "\n", no_speed << "\n", legs << "\n";
  }
  ASSERT_GT(slow_rows, 100);
  WriteFileAtomically(dir / "slow.csv", slow.str());
  WriteFileAtomically(dir / "no_speed.csv", no_speed.str());
  WriteFileAtomically(dir / "legs.csv", legs.str());
  const auto run = [&](const std::string& gt, const std::string& flags, int want_exit = 0) {
    const auto json = dir / "track.json";
    std::filesystem::remove(json);
    const auto r = testing::RunLookout("track --log '" + (dir / "static.robotlaser1.log").string() + "' --gt '" +
                                       (dir / gt).string() + "' --json '" + json.string() +
                                       "' --max-range 15 --resolution 0.03 --neighbour-radius 1 --track-gate 0.25 " + flags);
    EXPECT_EQ(r.exit_code, want_exit) << r.output;
    return std::make_pair(r, std::filesystem::exists(json) ? nlohmann::json::parse(ReadFile(json)) : nlohmann::json());
  };
  const auto all = run("slow.csv", "").second;
  const auto [out, moving] = run("slow.csv", "--gt-min-speed 0.3");
  EXPECT_FALSE(all.contains("ignored_truths"));
  EXPECT_EQ(moving["ignored_truths"].get<int64_t>(), slow_rows);
  EXPECT_EQ(moving["gt_min_speed_mps"].get<double>(), 0.3);
  EXPECT_EQ(moving["truth_speeds"]["from_column"].get<int64_t>(), all["true_positives"].get<int64_t>() +
                                                                      all["false_negatives"].get<int64_t>());
  const auto scored = [](const nlohmann::json& j) { return j["true_positives"].get<int64_t>() + j["false_negatives"].get<int64_t>(); };
  EXPECT_EQ(scored(moving), scored(all) - slow_rows);
  // The slow walker's objects count neither way: true positives lose them, false positives do not gain.
  EXPECT_EQ(moving["true_positives"].get<int64_t>(),
            all["true_positives"].get<int64_t>() - moving["ignored_detections"].get<int64_t>());
  EXPECT_EQ(moving["false_positives"], all["false_positives"]);
  EXPECT_NE(out.output.find("labelled objects slower than 0.3 m/s not scored: " + std::to_string(slow_rows)),
            std::string::npos) << out.output;
  // Estimated from person_id: the simulated walkers walk at 0.5 m/s or more, so nearly every
  // label is scored (a few stay unknown at the log's ends: scored as moving too).
  const auto estimated = run("no_speed.csv", "--gt-min-speed 0.3").second;
  EXPECT_GT(estimated["truth_speeds"]["estimated"].get<int64_t>(), 0);
  EXPECT_EQ(estimated["truth_speeds"]["from_column"].get<int64_t>(), 0);
  EXPECT_LT(estimated["ignored_truths"].get<int64_t>(), 0.05 * scored(all));
  // leg_index numbers labels within a scan: no speed can be estimated, and the run says why.
  const auto refused = run("legs.csv", "--gt-min-speed 0.3", 1).first;
  EXPECT_NE(refused.output.find("legs.csv: --gt-min-speed:"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("'leg_index' numbers the labels of each scan"), std::string::npos) << refused.output;
  EXPECT_EQ(run("slow.csv", "--gt-min-speed -1", 2).first.exit_code, 2);
  const auto no_labels = testing::RunLookout("track --log '" + (dir / "static.robotlaser1.log").string() + "' --gt-min-speed 0.3");
  EXPECT_EQ(no_labels.exit_code, 2) << no_labels.output;
  EXPECT_NE(no_labels.output.find("--gt-min-speed needs --gt FILE"), std::string::npos) << no_labels.output;
}

// --pose-jitter / --heading-jitter: the same log with each scan's poses moved by a seeded
// sub-millimetre offset. The figures move a little and not at all without it; the JSON says
// which jitter it was; a bound out of range is a usage error naming it.
TEST(TrackCommandTest, PoseJitterMeasuresTheSameLogOverAgainSlightlyMoved) {
  const auto dir = testing::ScratchDir("jitter");
  // The static scenario: a static sensor is never scan-matched, so the poses that reach the
  // grid are the jittered ones, as they are.
  const auto sim = testing::RunLookout("sim --scenario static --duration 10 --plain --out '" + dir.string() + "'");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto run = [&](const std::string& flags, int want_exit = 0) {
    const auto json = dir / "track.json", jsonl = dir / "track.jsonl";
    std::filesystem::remove(json);
    const auto r = testing::RunLookout("track --log '" + (dir / "static.robotlaser1.log").string() + "' --gt '" +
                                       (dir / "static.gt.csv").string() + "' --json '" + json.string() + "' --jsonl '" +
                                       jsonl.string() + "' --max-range 15 --resolution 0.03 --neighbour-radius 1 --track-gate 0.25 " + flags);
    EXPECT_EQ(r.exit_code, want_exit) << r.output;
    if (want_exit != 0) return std::make_tuple(r, nlohmann::json(), std::vector<nlohmann::json>());
    return std::make_tuple(r, nlohmann::json::parse(ReadFile(json)), Lines(jsonl));
  };
  const auto [r0, plain, plain_lines] = run("");
  const auto [r1, zero, zero_lines] = run("--pose-jitter 0 --heading-jitter 0 --jitter-seed 5");
  EXPECT_EQ(zero["true_positives"], plain["true_positives"]);
  EXPECT_EQ(zero["false_positives"], plain["false_positives"]);
  EXPECT_FALSE(zero.contains("pose_jitter_m"));
  const auto [r2, a, a_lines] = run("--pose-jitter 0.0001 --heading-jitter 0.0001 --jitter-seed 5");
  const auto [r3, b, b_lines] = run("--pose-jitter 0.0001 --heading-jitter 0.0001 --jitter-seed 5");
  EXPECT_EQ(a["pose_jitter_m"].get<double>(), 0.0001);
  EXPECT_EQ(a["heading_jitter_deg"].get<double>(), 0.0001);
  EXPECT_EQ(a["jitter_seed"].get<int64_t>(), 5);
  EXPECT_EQ(a["true_positives"], b["true_positives"]);  // a seed is one log
  ASSERT_EQ(a_lines.size(), plain_lines.size());
  double largest = 0;
  int moved = 0;
  for (size_t k = 0; k < a_lines.size(); ++k) {
    const double d = std::hypot(a_lines[k]["laser"][0].get<double>() - plain_lines[k]["laser"][0].get<double>(),
                                a_lines[k]["laser"][1].get<double>() - plain_lines[k]["laser"][1].get<double>());
    largest = std::max(largest, d);
    moved += d > 0;
  }
  // Every laser pose moved, by at most sqrt(2) x 0.1 mm.
  EXPECT_EQ(moved, static_cast<int>(a_lines.size()));
  EXPECT_LE(largest, 1.5e-4);
  EXPECT_NEAR(a["precision"].get<double>(), plain["precision"].get<double>(), 0.05);
  EXPECT_NEAR(a["recall"].get<double>(), plain["recall"].get<double>(), 0.05);
  const auto [bad, unused1, unused2] = run("--pose-jitter 2", 2);
  EXPECT_NE(bad.output.find("PoseJitterOptions.xy_m = 2"), std::string::npos) << bad.output;
  const auto [bad_heading, unused3, unused4] = run("--heading-jitter 10", 2);
  EXPECT_NE(bad_heading.output.find("--heading-jitter 10"), std::string::npos) << bad_heading.output;
}

}  // namespace
}  // namespace lookout
