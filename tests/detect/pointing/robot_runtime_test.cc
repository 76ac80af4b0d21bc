#include "detect/pointing/robot_runtime.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>

#include "detect/devices/ptu_driver.h"
#include "detect/devices/emulation/ptu_emulator.h"
#include "detect/devices/ptu_motion_model.h"

namespace lookout::pointing {
namespace {

// One walker circling the robot at 4 m, 1 m/s, seen every 25 ms; truth = the walker.
class CircleLaser : public LaserSource {
 public:
  explicit CircleLaser(int scans) : scans_(scans) {}
  bool Next(LaserFrame* f) override {
    if (k_ >= scans_) return false;
    f->t = k_ * 0.025;
    const double a = 0.25 * f->t + 0.3;  // 1 m/s at 4 m
    f->robot = {};
    f->objects = {{4 * std::cos(a), 4 * std::sin(a)}};
    f->has_truth = true;
    f->truth = {{7, f->objects[0]}};
    ++k_;
    return true;
  }

 private:
  int scans_, k_ = 0;
};

// A pan unit that follows the motion model on the loop's clock.
class ModelUnit : public devices::PanUnit {
 public:
  bool CommandPan(double p) override {
    calls_outside_cycles += !in_cycle;
    if (refuse_commands > 0) {
      --refuse_commands;
      return false;
    }
    model_.SetTarget(p * 1000);
    ++commands;
    return true;
  }
  std::optional<double> ReadPan() override {
    calls_outside_cycles += !in_cycle;
    if (silent) return std::nullopt;
    return model_.position() / 1000;
  }
  void BeginCycle() override {
    nested_cycles += in_cycle;
    in_cycle = true;
    ++cycles;
  }
  void EndCycle() override { in_cycle = false; }
  void SetTime(double t) {
    if (t > t_) model_.Advance(t - t_);
    t_ = t;
  }
  double pan_speed_rad_s() const override { return 1.5; }
  double pan_acceleration_rad_s2() const override { return 3.0; }
  bool silent = false;
  int refuse_commands = 0;  // the next ones not taken, as by a PtuDriver out of cycle time
  int commands = 0;
  int cycles = 0, nested_cycles = 0, calls_outside_cycles = 0;
  bool in_cycle = false;

 private:
  devices::PtuMotionModel model_{{-3000, 3000, 1500, 3000}};  // milliradians
  double t_ = 0;
};

// Frames whose only content is the truth person's box where the geometry puts it.
class BoxCamera : public CameraSource {
 public:
  explicit BoxCamera(const CameraGeometry& g) : g_(g) {}
  bool Grab(double t, const Pose2D& robot, double pan, CameraFrame* f) override {
    f->image = cv::Mat(434, 572, CV_8UC3, cv::Scalar(0, 0, 0));
    f->has_people_truth = true;
    const double a = 0.25 * t + 0.3;
    const TargetView v = g_.View(robot, {4 * std::cos(a), 4 * std::sin(a)}, pan);
    if (v.in_view) {
      const cv::Rect box(static_cast<int>(v.column) - 20, 100, 40, 200);
      f->people = {{7, box, true}};
      cv::rectangle(f->image, box, cv::Scalar(255, 255, 255), cv::FILLED);
    } else {
      f->people.clear();
    }
    ++frames;
    return true;
  }
  int frames = 0;

 private:
  CameraGeometry g_;
};

// Finds white columns: a box around the white region, if any.
std::vector<FrameBox> WhiteBoxes(const cv::Mat& img) {
  cv::Mat grey, mask;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, mask, 128, 255, cv::THRESH_BINARY);
  const cv::Rect r = cv::boundingRect(mask);
  if (r.area() == 0) return {};
  return {{r, r}};
}

RuntimeOptions Options(PointingRule rule) {
  RuntimeOptions o;
  o.planner.rule = rule;
  o.roi_detection = false;
  return o;
}

TEST(RobotRuntimeTest, KeepsACirclingWalkerInViewAndIdentifiesItWithBothRules) {
  for (PointingRule rule : {PointingRule::kPaper, PointingRule::kPredictive}) {
    CircleLaser laser(400);
    ModelUnit unit;
    const RuntimeOptions o = Options(rule);
    BoxCamera camera{CameraGeometry(o.camera)};
    RobotRuntime rt(o, laser, &camera, WhiteBoxes, unit, [&](double t) { unit.SetTime(t); });
    int with_target = 0;
    const RuntimeSummary s = rt.Run([&](const CycleRecord& r) {
      if (r.target_id >= 0) {
        ++with_target;
        EXPECT_EQ(r.target_id, 1);
      }
    });
    EXPECT_EQ(s.cycles, 400);
    EXPECT_EQ(camera.frames, 250);  // 25 Hz over 10 s of 40 Hz scans
    // A track becomes the target once seen moving for target_speed_min_span_s (0.75 s:
    // 30 scans of 400, counted from its first, tentative, measurement; it is confirmed
    // after 3 hits within them), one scan of slack each way.
    const int span_scans = static_cast<int>(std::lround(o.target_speed_min_span_s * 40));
    EXPECT_GE(with_target, 400 - span_scans - 1);
    EXPECT_LE(with_target, 400 - span_scans + 1);
    EXPECT_GT(s.scored_cycles, 300);
    EXPECT_EQ(s.target_correct, s.scored_cycles) << ToString(rule);
    // The paper's rule lets the target leave the view before turning, so it loses it for
    // a few cycles at every edge crossing; the predictive rule turns ahead of it.
    EXPECT_GE(s.target_in_view_fraction(), rule == PointingRule::kPaper ? 0.85 : 0.97)
        << ToString(rule);
    ASSERT_TRUE(s.identified_fraction());
    EXPECT_GE(*s.identified_fraction(), 0.9) << ToString(rule);
    EXPECT_GT(unit.commands, 0);
  }
}

TEST(RobotRuntimeTest, PredictiveRuleKeepsTheTargetNearerTheCentre) {
  double mean_offset[2];
  for (int i = 0; i < 2; ++i) {
    const PointingRule rule = i == 0 ? PointingRule::kPaper : PointingRule::kPredictive;
    CircleLaser laser(400);
    ModelUnit unit;
    RobotRuntime rt(Options(rule), laser, nullptr, {}, unit, [&](double t) { unit.SetTime(t); });
    double sum = 0;
    int n = 0;
    rt.Run([&](const CycleRecord& r) {
      if (!r.target_in_view) return;
      sum += std::abs(r.predicted_column - 286);
      ++n;
    });
    mean_offset[i] = sum / n;
  }
  EXPECT_LT(mean_offset[1], mean_offset[0]);
}

// A walker at 4-6 m, plus a "moving" object that is static structure flickering in place
// at 2 m (as the grid reports for a wall edge while the robot drives), plus a ghost that is
// measured for 0.5 s and then only coasts.
class ClutterLaser : public LaserSource {
 public:
  bool Next(LaserFrame* f) override {
    if (k_ >= 400) return false;
    f->t = k_ * 0.025;
    f->robot = {};
    const Eigen::Vector2d walker(5 + std::cos(0.3 * f->t), 3 * std::sin(0.3 * f->t));
    const Eigen::Vector2d flicker(0.5 + 0.04 * ((k_ * 7919) % 5 - 2), 2.0);
    f->objects = {walker, flicker};
    if (f->t < 0.5) f->objects.push_back({1.0 + f->t, -1.0});  // a ghost, then silence
    f->has_truth = true;
    f->truth = {{3, walker}};
    ++k_;
    return true;
  }

 private:
  int k_ = 0;
};

TEST(RobotRuntimeTest, TargetIsTheWalkerNotFlickeringStructureOrACoastingGhost) {
  for (bool literal : {false, true}) {
    ClutterLaser laser;
    ModelUnit unit;
    RuntimeOptions o = Options(PointingRule::kPaper);
    if (literal) {  // SPEC §5 literally: every confirmed track, nearest first
      o.target_max_coast_s = 1e9;
      o.target_min_speed_mps = 0;
      o.target_switch_margin_m = 0;
      o.target_heir_gate_m = 0;   // no heir of a lost candidate skips the speed test
      o.walker_memory = false;    // no remembered walker does either
    }
    RobotRuntime rt(o, laser, nullptr, {}, unit, [&](double t) { unit.SetTime(t); });
    const RuntimeSummary s = rt.Run();
    ASSERT_GT(s.scored_cycles, 300);
    if (literal)
      EXPECT_LT(s.target_correct_fraction(), 0.1);  // the flicker at 2 m is nearer
    else
      EXPECT_GE(s.target_correct_fraction(), 0.97);
  }
}

// Walker A runs along +y at x = 3 (2 m/s), is lost for 0.4 s at t = 3 s, and is seen again
// 0.45 m behind where it was last measured, walking back (-y, 1 m/s): too far from its
// coasting track's prediction, so the tracker starts a new track. Walker B walks at x = 6.
// Truth: the walkers the laser sees.
class TurningRunnerLaser : public LaserSource {
 public:
  bool Next(LaserFrame* f) override {
    if (k_ >= 240) return false;
    f->t = k_ * 0.025;
    f->robot = {};
    const Eigen::Vector2d b(6.0, -3.0 + f->t);
    f->objects = {b};
    f->truth = {{2, b}};
    const double turn = 3.0;
    if (f->t < turn || f->t >= turn + 0.4) {
      const Eigen::Vector2d a = f->t < turn ? Eigen::Vector2d(3.0, -4.0 + 2 * f->t)
                                            : Eigen::Vector2d(3.0, 2.0 - 0.025 - 0.45 - (f->t - turn - 0.4));
      f->objects.push_back(a);
      f->truth.push_back({1, a});
    }
    f->has_truth = true;
    ++k_;
    return true;
  }

 private:
  int k_ = 0;
};

// The tracker's new track on a walker it lost a moment ago (here: turning round) inherits
// the walker's standing: it is the target at once, not after target_speed_min_span_s.
TEST(RobotRuntimeTest, NewTrackOnALostWalkerIsTheTargetAtOnce) {
  double fraction[2] = {0, 0};
  for (int heir : {0, 1}) {
    TurningRunnerLaser laser;
    ModelUnit unit;
    RuntimeOptions o = Options(PointingRule::kPaper);
    if (!heir) o.target_heir_gate_m = 0;
    RobotRuntime rt(o, laser, nullptr, {}, unit, [&](double t) { unit.SetTime(t); });
    fraction[heir] = rt.Run().target_correct_fraction();
  }
  EXPECT_GE(fraction[1], 0.95) << fraction[0];
  EXPECT_GE(fraction[1], fraction[0] + 0.05);  // 0.75 s of the 6 s without it
}

// Issue 19's target choice: a wall-like cluster nearer than a walking person's legs. The
// "wall" is a ghost sliding along a wall at 2 m (0.5 m/s, so it passes the speed test
// as structure uncovered by a driving robot does); the legs walk at 5 m (1 m/s). Scores
// as the leg classifier gives them: the wall's segments -3 (a line), the legs' +1.5 but
// with the gait's dips: below the threshold every third scan, no segment every fifth.
// Truth: the person. Object order: the legs first, so a score read at the wrong index
// would land on the wall.
class WallAndLegsLaser : public LaserSource {
 public:
  explicit WallAndLegsLaser(bool scores = true) : scores_(scores) {}
  bool Next(LaserFrame* f) override {
    if (k_ >= 400) return false;
    f->t = k_ * 0.025;
    f->robot = {};
    const Eigen::Vector2d legs(5.0, -3.0 + 1.0 * f->t);
    const Eigen::Vector2d wall(2.0, -1.0 + 0.5 * f->t);  // 2.0-4.5 m away, the legs 5-8.6 m
    f->objects = {legs, wall};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    if (scores_) f->person_scores = {k_ % 5 == 0 ? nan : k_ % 3 == 0 ? -0.5f : 1.5f, -3.0f};
    else f->person_scores.clear();
    f->has_truth = true;
    f->truth = {{9, legs}};
    ++k_;
    return true;
  }

 private:
  bool scores_;
  int k_ = 0;
};

struct ChoiceRun {
  RuntimeSummary summary;
  std::vector<int> targets;  // per cycle
  std::vector<float> target_scores;
};

ChoiceRun RunChoice(TargetChoice choice, bool scores = true, double min_score = 0, double memory_s = 1.0) {
  WallAndLegsLaser laser(scores);
  ModelUnit unit;
  RuntimeOptions o = Options(PointingRule::kPaper);
  o.target_choice = choice;
  o.target_min_person_score = min_score;
  o.target_person_memory_s = memory_s;
  RobotRuntime rt(o, laser, nullptr, {}, unit, [&](double t) { unit.SetTime(t); });
  ChoiceRun run;
  run.summary = rt.Run([&](const CycleRecord& r) {
    run.targets.push_back(r.target_id);
    run.target_scores.push_back(r.target_person_score);
  });
  return run;
}

TEST(RobotRuntimeTest, PersonChoicePicksTheLegsWhereNearestPicksTheWall) {
  const ChoiceRun nearest = RunChoice(TargetChoice::kNearest);
  const ChoiceRun person = RunChoice(TargetChoice::kPersonLikely);
  ASSERT_GT(nearest.summary.scored_cycles, 300);
  ASSERT_EQ(person.summary.scored_cycles, nearest.summary.scored_cycles);
  EXPECT_LT(nearest.summary.target_correct_fraction(), 0.05);  // the wall, nearer
  EXPECT_EQ(nearest.summary.person_like_target_cycles, 0);
  // The legs, from the first cycle they are a candidate on: the track's score is its best
  // over the last second, so the gait's dips do not hand the target to the wall.
  EXPECT_GE(person.summary.target_correct_fraction(), 0.97);
  // Every cycle with a target has the legs' track, person-like, at its best score.
  const int with_target = static_cast<int>(
      std::count_if(person.targets.begin(), person.targets.end(), [](int id) { return id >= 0; }));
  EXPECT_GT(with_target, 300);
  EXPECT_EQ(person.summary.person_like_target_cycles, with_target);
  for (size_t i = 0; i < person.targets.size(); ++i) {
    if (person.targets[i] >= 0) {
      EXPECT_FLOAT_EQ(person.target_scores[i], 1.5f) << i;
    }
  }
}

TEST(RobotRuntimeTest, PersonChoiceFallsBackToTheNearestWhenNoScorePasses) {
  const ChoiceRun nearest = RunChoice(TargetChoice::kNearest);
  // No classifier (no scores), or a threshold nothing reaches: the nearest, cycle by cycle.
  for (const ChoiceRun& run : {RunChoice(TargetChoice::kPersonLikely, /*scores=*/false),
                               RunChoice(TargetChoice::kPersonLikely, true, /*min_score=*/2.0)}) {
    EXPECT_EQ(run.targets, nearest.targets);
    EXPECT_EQ(run.summary.target_correct, nearest.summary.target_correct);
    EXPECT_EQ(run.summary.person_like_target_cycles, 0);
  }
  // Without the score memory the legs fail the test on every dip (a third of the scans
  // below the threshold, a fifth with no segment) and the wall takes the target then.
  const ChoiceRun forgetful = RunChoice(TargetChoice::kPersonLikely, true, 0, /*memory_s=*/0);
  EXPECT_LT(forgetful.summary.target_correct_fraction(), 0.7);
  EXPECT_GT(forgetful.summary.target_correct_fraction(), 0.4);
}

TEST(RobotRuntimeTest, PersonScoresOfAnotherLengthThanTheObjectsAreAnError) {
  class BadLaser : public LaserSource {
   public:
    bool Next(LaserFrame* f) override {
      f->objects = {{1, 0}, {2, 0}};
      f->person_scores = {0.5f};
      return true;
    }
  } laser;
  ModelUnit unit;
  RobotRuntime rt(Options(PointingRule::kPaper), laser, nullptr, {}, unit);
  EXPECT_THROW(rt.Run(), std::invalid_argument);
}

TEST(RobotRuntimeTest, LoopKeepsRunningWhenThePanUnitIsSilent) {
  CircleLaser laser(120);
  ModelUnit unit;
  unit.silent = true;
  RobotRuntime rt(Options(PointingRule::kPaper), laser, nullptr, {}, unit);
  const RuntimeSummary s = rt.Run();
  EXPECT_EQ(s.cycles, 120);
  EXPECT_EQ(s.ptu_failures, 120);
}

// Every cycle's ReadPan and CommandPan lie inside one BeginCycle/EndCycle of the unit (they
// share its timeout); a command the unit does not take (no time left) is sent again the
// next cycle, and the cycle records ptu_ok = false.
TEST(RobotRuntimeTest, EachCyclesPanCallsShareOneCycleOfTheUnit) {
  CircleLaser laser(120);
  ModelUnit unit;
  RobotRuntime rt(Options(PointingRule::kPaper), laser, nullptr, {}, unit, [&](double t) { unit.SetTime(t); });
  unit.refuse_commands = 3;
  std::vector<int> commanded, refused;
  const RuntimeSummary s = rt.Run([&](const CycleRecord& r) {
    if (!r.pan_command) return;
    commanded.push_back(r.cycle);
    if (!r.ptu_ok) refused.push_back(r.cycle);
  });
  EXPECT_EQ(s.cycles, 120);
  EXPECT_EQ(unit.cycles, 120);
  EXPECT_EQ(unit.nested_cycles, 0);
  EXPECT_EQ(unit.calls_outside_cycles, 0);
  EXPECT_FALSE(unit.in_cycle);
  // The first command and its two retries, in the cycles that follow it, are refused;
  // the third retry is taken.
  ASSERT_GE(commanded.size(), 4u);
  ASSERT_EQ(refused.size(), 3u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(commanded[k], commanded[0] + k) << k;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(refused[k], commanded[k]) << k;
  EXPECT_EQ(unit.commands, static_cast<int>(commanded.size()) - 3);
}

TEST(RobotRuntimeTest, LoopKeepsRunningWithASilentEmulatedPtu) {
  devices::PtuEmulator emu;
  emu.Start();
  devices::PtuDriverOptions d;
  d.device = emu.slave_path();
  d.timeout_ms = 50;
  d.reconnect_interval_ms = 200;
  devices::PtuDriver ptu(d);
  // The short timeout is for the silent unit below; on a loaded machine (the sanitizer
  // pass beside other builds) the healthy handshake can take longer than 50 ms: retried.
  for (int attempt = 0;; ++attempt) {
    try {
      ptu.Connect();
      break;
    } catch (const std::runtime_error& e) {
      if (attempt == 50) FAIL() << e.what();
    }
  }
  const long connect_timeouts = ptu.timeouts();
  emu.SetSilent(true);
  CircleLaser laser(80);
  RobotRuntime rt(Options(PointingRule::kPaper), laser, nullptr, {}, ptu);
  int answered = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const RuntimeSummary s = rt.Run([&](const CycleRecord& r) { answered += r.ptu_ok; });
  EXPECT_EQ(s.cycles, 80);
  EXPECT_EQ(answered, 0);
  EXPECT_EQ(s.ptu_failures, 80);
  // Fails fast between reconnect attempts: far less than one timeout per cycle.
  EXPECT_LT(ptu.timeouts() - connect_timeouts, 10);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
}

TEST(RobotRuntimeTest, ValidateNamesTheField) {
  RuntimeOptions o;
  o.th_u_px = 0;
  try {
    o.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("th_u_px"), std::string::npos);
  }
  o = RuntimeOptions{};
  o.target_heir_gate_m = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  for (auto bad : {+[](RuntimeOptions& r) { r.target_person_memory_s = -1; },
                   +[](RuntimeOptions& r) { r.target_min_person_score = std::numeric_limits<double>::infinity(); }}) {
    o = RuntimeOptions{};
    bad(o);
    try {
      o.Validate();
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("target_"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(ParseTargetChoice("person"), TargetChoice::kPersonLikely);
  EXPECT_EQ(ParseTargetChoice(ToString(TargetChoice::kNearest)), TargetChoice::kNearest);
  try {
    ParseTargetChoice("legs");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected nearest or person"), std::string::npos);
  }
}

}  // namespace
}  // namespace lookout::pointing
