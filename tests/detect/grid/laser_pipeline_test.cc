#include "detect/grid/laser_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "datasets/simulator.h"

namespace lookout::grid {
namespace {

std::vector<datasets::SimulatedScan> StaticScenario(double seconds) {
  datasets::SimulatorOptions so;
  so.scenario = datasets::ScenarioKind::kStatic;
  so.duration_s = seconds;
  return datasets::Simulate(so);
}

LaserPipelineOptions Options() {
  LaserPipelineOptions o;
  o.grid.resolution_m = 0.03;  // the runtime's grid: quick
  return o;
}

// The pipeline is the grid and the detector in that order, from the laser's position:
// the same objects, counters and insert statistics as driving the two by hand.
TEST(LaserPipelineTest, IsTheGridThenTheDetectorFromTheLaserPosition) {
  const auto scans = StaticScenario(3.0);
  ASSERT_GT(scans.size(), 100u);
  LaserPipeline pipeline(Options());
  OccupancyGrid grid(Options().grid);
  MovingObjectDetector detector(Options().objects);
  int with_objects = 0;
  for (const auto& s : scans) {
    const MovingDetection& got = pipeline.Process(s.scan);
    const ScanInsertStats want_stats = grid.InsertScan(s.scan);
    const MovingDetection want =
        detector.Detect(grid, s.scan);
    EXPECT_EQ(pipeline.insert_stats().cells_visited, want_stats.cells_visited);
    EXPECT_EQ(pipeline.insert_stats().hits, want_stats.hits);
    ASSERT_EQ(got.objects.size(), want.objects.size());
    for (size_t i = 0; i < want.objects.size(); ++i) {
      EXPECT_EQ(got.objects[i].centroid, want.objects[i].centroid);
      EXPECT_EQ(got.objects[i].cells, want.objects[i].cells);
    }
    EXPECT_EQ(got.eq3_moving, want.eq3_moving);
    EXPECT_EQ(got.lost, want.lost);
    EXPECT_EQ(pipeline.Centroids().size(), got.objects.size());
    with_objects += !got.objects.empty();
  }
  EXPECT_GT(with_objects, static_cast<int>(scans.size()) / 2) << "the walkers were not found";
  // Tracking is off by default: the runtime tracks in its own loop.
  EXPECT_TRUE(pipeline.tracks().empty());
}

// With tracking on, the walkers of the static scenario become confirmed tracks near the
// simulator's truth.
TEST(LaserPipelineTest, TracksTheWalkersWhenAsked) {
  const auto scans = StaticScenario(3.0);
  LaserPipelineOptions o = Options();
  o.track = true;
  LaserPipeline pipeline(o);
  for (const auto& s : scans) pipeline.Process(s.scan);
  const auto& last = scans.back();
  ASSERT_FALSE(last.people.empty());
  int near_truth = 0;
  for (const Track& t : pipeline.tracks()) {
    if (!t.confirmed) continue;
    for (const auto& p : last.people) near_truth += (t.position - p.odom).norm() < 0.5;
  }
  EXPECT_GE(near_truth, 1);
}

// Track evidence (on by default) holds objects back only on scans after a laser step of
// track_motion_min_step_m: on a static sensor it changes nothing; asked on every scan
// (0), it holds back the walkers' first scans, until their tracks have moved.
TEST(LaserPipelineTest, TrackMotionHoldsBackOnlyAfterALaserStep) {
  const auto scans = StaticScenario(3.0);
  LaserPipelineOptions plain = Options(), every = Options();
  plain.evidence.require_track_motion = false;
  every.evidence.track_motion_min_step_m = 0;
  ASSERT_TRUE(Options().evidence.require_track_motion);
  ASSERT_GT(Options().evidence.track_motion_min_step_m, 0);
  LaserPipeline by_default(Options()), off(plain), always(every);
  int64_t objects = 0, objects_off = 0, objects_always = 0, held = 0, held_always = 0;
  for (const auto& s : scans) {
    const MovingDetection& a = by_default.Process(s.scan);
    const MovingDetection& b = off.Process(s.scan);
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (size_t i = 0; i < a.objects.size(); ++i) EXPECT_EQ(a.objects[i].centroid, b.objects[i].centroid);
    objects += static_cast<int64_t>(a.objects.size());
    objects_off += static_cast<int64_t>(b.objects.size());
    held += by_default.held_back();
    objects_always += static_cast<int64_t>(always.Process(s.scan).objects.size());
    held_always += always.held_back();
  }
  EXPECT_EQ(held, 0);
  EXPECT_GT(objects, 0);
  EXPECT_GT(held_always, 0);
  EXPECT_LT(objects_always, objects_off);
  // The step: the larger of the translation and the turn (radians) times 1 m.
  EXPECT_NEAR(SensorStep({0, 0, 0}, {0.03, 0.04, 0}), 0.05, 1e-12);
  EXPECT_NEAR(SensorStep({1, 1, 3.1}, {1, 1, -3.1}), 2 * M_PI - 6.2, 1e-9);  // across +-pi
  LaserPipelineOptions bad = Options();
  bad.evidence.track_motion_min_step_m = -1;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(LaserPipelineTest, ValidateNamesTheComponentsField) {
  LaserPipelineOptions o;
  o.grid.resolution_m = -1;
  try {
    o.Validate();
    FAIL() << "a negative resolution passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LaserPipeline{o}, std::invalid_argument);
}

// The self filter runs first: the returns inside its laser-frame boxes never reach the
// matcher or the grid (they are invalid readings there), the others are as without it.
TEST(LaserPipelineTest, SelfBoxesDropTheirReturnsBeforeTheGrid) {
  const auto scans = StaticScenario(1.0);
  LaserPipelineOptions boxed = Options();
  boxed.self_filter.boxes = {{-100, 0, 100, 100}};  // everything on the laser's left
  LaserPipeline plain(Options()), filtered(boxed);
  int64_t dropped = 0;
  for (const auto& s : scans) {
    plain.Process(s.scan);
    filtered.Process(s.scan);
    int left = 0;
    for (size_t i = 0; i < s.scan.ranges.size(); ++i)
      left += s.scan.Kind(i) == BeamKind::kHit && std::sin(s.scan.Angle(i)) >= 0;
    EXPECT_EQ(filtered.self_filtered(), left);
    EXPECT_EQ(plain.self_filtered(), 0);
    EXPECT_EQ(filtered.insert_stats().hits, plain.insert_stats().hits - left);
    EXPECT_EQ(filtered.insert_stats().invalid, plain.insert_stats().invalid + left);
    dropped += left;
  }
  EXPECT_GT(dropped, 0);
  boxed.self_filter.boxes = {{1, 0, 0, 1}};
  try {
    boxed.Validate();
    FAIL() << "an empty box passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SelfFilterOptions.boxes[0].x_max"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LaserPipeline{boxed}, std::invalid_argument);
}

// With the shipped leg classifier: the detector's objects are the same, each with the score
// of the segment on it; the leg rules only append objects, marked from_legs. (The simulated
// legs, ideal discs seen by 1081 beams, score below the threshold: the model knows the
// real logs' legs only, docs/GRID.md.)
TEST(LaserPipelineTest, LegModelScoresObjectsAndOnlyAppendsLegs) {
  const auto scans = StaticScenario(3.0);
  const auto model = std::make_shared<const LegModel>(
      LoadLegModel(std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "legs_v1.lkleg"));
  LaserPipelineOptions scored = Options(), added = Options();
  scored.legs.model = added.legs.model = model;
  scored.legs.add_legs = false;
  LaserPipeline plain(Options()), a(scored), b(added);
  int objects = 0, with_score = 0;
  for (const auto& s : scans) {
    const MovingDetection& want = plain.Process(s.scan);
    const MovingDetection& got = a.Process(s.scan);
    const MovingDetection& more = b.Process(s.scan);
    ASSERT_EQ(got.objects.size(), want.objects.size());
    ASSERT_GE(more.objects.size(), want.objects.size());
    EXPECT_EQ(a.legs_added(), 0);
    EXPECT_EQ(b.legs_added(), static_cast<int>(more.objects.size() - want.objects.size()));
    for (size_t i = 0; i < want.objects.size(); ++i) {
      EXPECT_EQ(got.objects[i].centroid, want.objects[i].centroid);
      EXPECT_EQ(more.objects[i].centroid, want.objects[i].centroid);
      EXPECT_TRUE(std::isnan(want.objects[i].person_score));
      ++objects;
      with_score += std::isfinite(got.objects[i].person_score);
    }
    for (size_t i = want.objects.size(); i < more.objects.size(); ++i) {
      EXPECT_TRUE(more.objects[i].from_legs);
      EXPECT_GE(more.objects[i].person_score, model->decision_threshold + scored.legs.chain_score_offset);
    }
    EXPECT_EQ(a.segments().size(), a.segment_scores().size());
  }
  ASSERT_GT(objects, 100);
  EXPECT_GT(with_score, objects * 9 / 10);
}

TEST(LaserPipelineTest, LegOptionsValidateNamesTheField) {
  LaserPipelineOptions o;
  o.legs.min_free_fraction = 2;
  try {
    o.Validate();
    FAIL() << "a fraction of 2 passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_free_fraction"), std::string::npos) << e.what();
  }
  o.legs = {};
  o.legs.chain_score_offset = 0.5;
  EXPECT_THROW(LaserPipeline{o}, std::invalid_argument);
}

}  // namespace
}  // namespace lookout::grid
