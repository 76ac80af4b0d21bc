// Issue 19's goals that docs/GRID.md states as met ("Issue 19's lines with session 18's
// defaults"), kept as tests of `lookout track` through its documented commands, so that
// no later change to the laser pipeline's defaults undoes one of them unseen:
// - the four simulated scenarios keep precision and recall >= 0.95 on the runtime grid
//   (TrackGoalsScenarioTest);
// - buildings where almost nothing moves read at most 0.3 moving objects a scan, and on
//   robotdata1.log so do the objects away from the person walking ahead;
// - on the leg-labelled logs (static sensor), the leave-one-log-out leg models find at
//   least 0.8 of the labelled legs at 0.3 m, at a precision no lower than the issue's
//   baseline;
// - walkers added to a real moving-robot log (`lookout sim --log`) are found as people at
//   0.5 m, and scan matching with track evidence (the runtime's defaults) keeps far fewer
//   of the log's ghosts than the bare grid does.
// The full set of figures (every log, seeds 9-16, the walkers pooled over three seeds, the
// speed) is scripts/laser_figures.sh, which is too long for the tests.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

namespace fs = std::filesystem;

// The runtime's laser options (configs/robot.example.yml), as the issue states them.
const char kRuntime[] = " --max-range 15 --resolution 0.03 --neighbour-radius 1 --track-gate 0.25";

std::string Quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// `lookout track ARGS --json DIR/NAME.json`: its JSON document (a failed run fails the test).
nlohmann::json Track(const std::string& args, const fs::path& dir, const std::string& name) {
  const auto json = dir / (name + ".json");
  const auto r = testing::RunLookout("track " + args + " --json " + Quoted(json));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0 || !fs::exists(json)) return nlohmann::json::object();
  return nlohmann::json::parse(ReadFile(json));
}

double Get(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : -1.0;
}

// One test a scenario, so that ctest runs them side by side.
class TrackGoalsScenarioTest : public ::testing::TestWithParam<std::string> {};

TEST_P(TrackGoalsScenarioTest, SimulatedScenarioKeepsPrecisionAndRecallOnTheRuntimeGrid) {
  const std::string s = GetParam();
  const auto dir = testing::ScratchDir(s);
  const auto sim = testing::RunLookout("sim --scenario " + s + " --seed 1 --out " + Quoted(dir));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto j = Track("--log " + Quoted(dir / (s + ".robotlaser1.log.gz")) + " --gt " + Quoted(dir / (s + ".gt.csv")) +
                           kRuntime,
                       dir, s);
  EXPECT_GE(Get(j, "precision"), 0.95) << s << ": " << j.dump();
  EXPECT_GE(Get(j, "recall"), 0.95) << s << ": " << j.dump();
}

INSTANTIATE_TEST_SUITE_P(Scenarios, TrackGoalsScenarioTest, ::testing::Values("static", "moving", "loop", "crowded"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// csail.log and CMU's robotdata2-5: buildings where almost nothing moves (before scan
// matching and track evidence, 3.06 and 0.78-1.53 objects a scan). robotdata1.log is not
// here: a person walks ahead of the robot through most of it (docs/GRID.md;
// TrackCommandTest.PersonLikeObjectsTellAWalkerFromGhosts).
TEST(TrackGoalsTest, BuildingsWhereLittleMovesReadFewMovingObjects) {
  const auto dir = testing::ScratchDir("buildings");
  for (const std::string log : {"freiburg_robotmapping_csail/csail.log", "cmu_wean_hall/robotdata2.log",
                                "cmu_wean_hall/robotdata3.log", "cmu_wean_hall/robotdata4.log",
                                "cmu_wean_hall/robotdata5.log"}) {
    LOOKOUT_REQUIRE_DATA("laser/" + log);
    const auto j = Track("--log " + Quoted(testing::DataRoot() / "laser" / log) + kRuntime, dir,
                         fs::path(log).stem().string());
    const double objects = Get(j, "objects_per_scan");
    EXPECT_GE(objects, 0.0) << log << ": " << j.dump();
    EXPECT_LE(objects, 0.3) << log;
  }
}

// robotdata1.log reads 1.17 objects a scan because a person walks ahead of the robot
// (docs/GRID.md). scripts/person_ahead.py finds that person in the raw ranges alone (a leg
// pair ahead) and counts the objects away from them: 0.262 a scan, against 1.781 for the
// bare grid. That figure moves between 0.236 and 0.326 when the poses are jittered by
// 0.1 mm (track --pose-jitter, seeds 1-8), so the bound here is 0.35: it catches the ghosts
// coming back, not the jitter. The person must be reported, and the same finder sees a leg
// pair in fewer than 1 % of robotdata3's scans, where nobody walks: it is no detector of
// any structure.
TEST(TrackGoalsTest, Robotdata1ReadsFewObjectsAwayFromThePersonAhead) {
  LOOKOUT_REQUIRE_DATA("laser/cmu_wean_hall/robotdata1.log");
  LOOKOUT_REQUIRE_DATA("laser/cmu_wean_hall/robotdata3.log");
  if (std::system("python3 -c '' 2>/dev/null") != 0) GTEST_SKIP() << "python3 missing (scripts/setup.sh)";
  const auto dir = testing::ScratchDir("person");
  // --leg-model with --no-legs scores the objects and leaves them as they are.
  const std::string scored = " --leg-model " + Quoted(fs::path(LOOKOUT_SOURCE_DIR) / "models/legs_v1.lkleg") + " --no-legs";
  const auto person = [&](const std::string& name) {
    const fs::path log = testing::DataRoot() / "laser/cmu_wean_hall" / (name + ".log");
    const fs::path jsonl = dir / (name + ".jsonl"), out = dir / (name + ".person.json");
    const auto j = Track("--log " + Quoted(log) + kRuntime + scored + " --jsonl " + Quoted(jsonl), dir, name);
    const std::string cmd = "python3 " + Quoted(fs::path(LOOKOUT_SOURCE_DIR) / "scripts/person_ahead.py") + " " +
                            Quoted(log) + " " + Quoted(jsonl) + " > " + Quoted(out);
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return std::pair(j, fs::exists(out) ? nlohmann::json::parse(ReadFile(out)) : nlohmann::json::object());
  };
  const auto [track1, p1] = person("robotdata1");
  EXPECT_GT(Get(track1, "objects_per_scan"), 0.8) << track1.dump();  // the person is reported ...
  EXPECT_GE(Get(p1, "labelled_scans"), 300) << p1.dump();            // ... and seen in half the scans
  EXPECT_GE(Get(p1, "on_person_per_labelled_scan"), 0.8) << p1.dump();
  EXPECT_GE(Get(p1, "person_scans"), 500) << p1.dump();
  EXPECT_GE(Get(p1, "elsewhere_per_person_scan"), 0.0) << p1.dump();
  EXPECT_LE(Get(p1, "elsewhere_per_person_scan"), 0.35) << p1.dump();
  // About half of those look like people too (others walking past, scored by the leg
  // model); what looks like no one, the ghosts proper, reads 0.134 (0.125-0.206 jittered),
  // so 0.25 is the bound, below the 0.3.
  const double person_like = Get(p1, "elsewhere_person_like_per_person_scan");
  EXPECT_GT(person_like, 0.05) << p1.dump();
  EXPECT_LE(Get(p1, "elsewhere_per_person_scan") - person_like, 0.25) << p1.dump();
  const auto [track3, p3] = person("robotdata3");
  EXPECT_GT(Get(p3, "scans"), 1000) << p3.dump();
  EXPECT_LT(Get(p3, "labelled_scans"), 0.01 * Get(p3, "scans")) << p3.dump();
}

// The leg protocol of docs/GRID.md's real-log table: each positive_N log with the leg model
// trained without it (`lookout train-legs --leave-one-out`), the labels' box plus 0.3 m
// (docs/notes/grid_recall.md), legs at 0.3 m, clusters at 0.1 m, 1 cm cells. The
// precisions are the "today" (session 3's defaults, no leg model).
TEST(TrackGoalsTest, LeaveOneOutLegModelsFindEightInTenLabelledLegs) {
  const fs::path legs = testing::DataRoot() / "laser/leg_tracker_bags";
  LOOKOUT_REQUIRE_DATA("laser/leg_tracker_bags/carmen_export/positive_1.gt_legs.csv");
  LOOKOUT_REQUIRE_DATA("laser/leg_tracker_bags/training/negative_2.bag");
  const auto dir = testing::ScratchDir("legs");
  const auto train = testing::RunLookout(
      "train-legs --positive-dir " + Quoted(legs / "carmen_export") + " --negative " +
      Quoted(legs / "training/negative_2.bag") + " --negative-topics /left_scan,/rear_scan,/right_scan --output " +
      Quoted(dir / "all.lkleg") + " --leave-one-out " + Quoted(dir / "loo"));
  ASSERT_EQ(train.exit_code, 0) << train.output;
  struct Log {
    int n;
    const char* roi;
    double baseline_precision;
  };
  for (const Log& l : {Log{1, "0.34,-1.02,5.28,0.53", 0.855}, Log{2, "0.19,-0.62,5.28,0.66", 0.795},
                       Log{3, "-0.06,-1.46,5.29,0.61", 0.764}, Log{4, "0.20,-0.58,3.15,0.52", 0.848},
                       Log{6, "-0.18,-0.57,5.19,0.79", 0.756}, Log{7, "0.07,-0.49,5.29,0.74", 0.907}}) {
    const std::string name = "positive_" + std::to_string(l.n);
    const auto j = Track("--log " + Quoted(legs / "carmen_export" / (name + ".robotlaser1.log.gz")) + " --gt " +
                             Quoted(legs / "carmen_export" / (name + ".gt_legs.csv")) + " --roi " + l.roi +
                             " --match-radius 0.3 --cluster-distance 0.1 --leg-model " +
                             Quoted(dir / "loo" / ("legs_without_" + name + ".lkleg")),
                         dir, name);
    EXPECT_GE(Get(j, "recall"), 0.8) << name << ": " << j.dump();
    EXPECT_GE(Get(j, "precision"), l.baseline_precision) << name << ": " << j.dump();
  }
}

// robotdata4.log (CMU, 1-degree beams, raw odometry) with 4 walkers of seed 2 (a seed of
// the walkers' report, docs/GRID.md "Walkers added to real logs"; there 0.81 / 0.77; one
// seed's figure is good to about +-0.03, the same section).
// The log's own ghosts count as false positives.
TEST(TrackGoalsTest, WalkersAddedToARealLogAreFoundAsPeopleAmongItsGhosts) {
  LOOKOUT_REQUIRE_DATA("laser/cmu_wean_hall/robotdata4.log");
  const auto dir = testing::ScratchDir("walkers");
  const auto sim = testing::RunLookout("sim --log " + Quoted(testing::DataRoot() / "laser/cmu_wean_hall/robotdata4.log") +
                                       " --seed 2 --out " + Quoted(dir));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string scored = "--log " + Quoted(dir / "robotdata4_walkers.robotlaser1.log.gz") + " --gt " +
                             Quoted(dir / "robotdata4_walkers.gt.csv") + " --match-radius 0.5" + kRuntime;
  const auto runtime = Track(scored, dir, "runtime");
  const auto bare = Track(scored + " --no-scan-matching --no-track-motion", dir, "bare");
  EXPECT_GE(Get(runtime, "recall"), 0.7) << runtime.dump();
  EXPECT_GE(Get(runtime, "precision"), 0.7) << runtime.dump();
  // The bare grid finds about as many walkers, among about twice as many ghosts.
  EXPECT_GE(Get(runtime, "recall"), Get(bare, "recall") - 0.1) << bare.dump();
  EXPECT_GE(Get(runtime, "precision"), 1.5 * Get(bare, "precision")) << bare.dump();
}

}  // namespace
}  // namespace lookout
