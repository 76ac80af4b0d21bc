#include "detect/grid/object_evidence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "detect/grid/occupancy_grid.h"

namespace lookout::grid {
namespace {

// A laser at the origin facing +x, 181 beams of 1 degree: every beam on a wall 5 m away,
// except those within `leg_deg` of ahead, which hit something at 2 m (0: none).
LaserScan Scan(double t, double leg_deg) {
  LaserScan s;
  s.timestamp = t;
  s.start_angle = -M_PI / 2;
  s.angle_increment = M_PI / 180;
  s.max_range = 30.0f;
  s.ranges.assign(181, 5.0f);
  for (int i = 0; i < 181; ++i)
    if (std::abs(i - 90) <= leg_deg) s.ranges[i] = 2.0f;
  return s;
}

// A grid that saw the wall (and the floor up to it free) for 10 scans, then the thing at
// 2 m ahead: its cells were free moments ago, the wall's never.
struct Scene {
  OccupancyGrid grid{[] {
    OccupancyGridOptions o;
    o.resolution_m = 0.03;
    return o;
  }()};
  LaserScan latest;
  Scene() {
    for (int k = 0; k < 10; ++k) grid.InsertScan(Scan(0.1 * k, 0));
    latest = Scan(1.0, 2);  // 5 beams at 2 m: 0.14 m wide
    grid.InsertScan(latest);
  }
};

// A confirmed, moving track last measured 0.1 s before the latest scan, predicted at `at`.
Track CoastingTrack(const Eigen::Vector2d& at) {
  Track t;
  t.id = 7;
  t.position = at;
  t.last_update = 1.0;
  t.last_measurement = 0.9;
  t.hits = 10;
  t.confirmed = true;
  t.moving = true;
  t.measured = false;
  return t;
}

ObjectEvidenceOptions On() {
  ObjectEvidenceOptions o;
  o.coast_report_s = 0.3;
  o.coast_min_returns = 3;
  return o;
}

TEST(ObjectEvidenceTest, ACoastingMovingTrackIsReportedOnReturnsWhereTheMapWasFree) {
  const Scene s;
  MovingDetection d;
  ASSERT_EQ(ReportCoastingTracks(d, {CoastingTrack({2.0, 0.0})}, s.latest, s.grid, On(), 2.0), 1);
  ASSERT_EQ(d.objects.size(), 1u);
  const MovingObject& o = d.objects[0];
  EXPECT_NEAR(o.centroid.x(), 2.0, 0.02);
  EXPECT_NEAR(o.centroid.y(), 0.0, 0.02);
  EXPECT_EQ(o.coasted, 1);
  EXPECT_EQ(o.id, 0);
  EXPECT_GE(o.cells, 3);
  EXPECT_LE(o.max.y() - o.min.y(), 0.15);
  EXPECT_EQ(static_cast<int>(d.moving_cells.size()), o.cells);
}

TEST(ObjectEvidenceTest, StructureTheMapNeverSawFreeSupportsNoTrack) {
  const Scene s;
  MovingDetection d;
  // On the wall at 5 m: plenty of returns, none in a cell ever seen free.
  EXPECT_EQ(ReportCoastingTracks(d, {CoastingTrack({5.0, 0.5})}, s.latest, s.grid, On(), 2.0), 0);
  // Nothing at all near the prediction.
  EXPECT_EQ(ReportCoastingTracks(d, {CoastingTrack({1.0, 1.0})}, s.latest, s.grid, On(), 2.0), 0);
  EXPECT_TRUE(d.objects.empty());
}

TEST(ObjectEvidenceTest, OnlyAShortCoastOfAMovingConfirmedUnmeasuredTrackIsReported) {
  const Scene s;
  const auto count = [&](const Track& t, const ObjectEvidenceOptions& o) {
    MovingDetection d;
    return ReportCoastingTracks(d, {t}, s.latest, s.grid, o, 2.0);
  };
  const Track base = CoastingTrack({2.0, 0.0});
  ASSERT_EQ(count(base, On()), 1);
  Track t = base;
  t.last_measurement = 0.6;  // 0.4 s ago
  EXPECT_EQ(count(t, On()), 0);
  t = base;
  t.moving = false;
  EXPECT_EQ(count(t, On()), 0);
  t = base;
  t.confirmed = false;
  EXPECT_EQ(count(t, On()), 0);
  t = base;
  t.measured = true;  // an object took it: nothing to add
  EXPECT_EQ(count(t, On()), 0);
  ObjectEvidenceOptions o = On();
  o.coast_min_returns = 6;  // the thing is 5 returns
  EXPECT_EQ(count(base, o), 0);
  o = On();
  o.coast_report_s = 0;  // off
  EXPECT_EQ(count(base, o), 0);
}

TEST(ObjectEvidenceTest, AReportedObjectNearTheSupportTakesItsPlace) {
  const Scene s;
  MovingDetection d;
  MovingObject near;
  near.centroid = {2.2, 0.1};
  near.min = {2.15, 0.05};
  near.max = {2.25, 0.15};
  near.cells = 4;
  d.objects.push_back(near);
  EXPECT_EQ(ReportCoastingTracks(d, {CoastingTrack({2.0, 0.0})}, s.latest, s.grid, On(), 2.0), 0);
  EXPECT_EQ(d.objects.size(), 1u);
  // The same object 1 m away leaves the coasting track its own.
  d.objects[0].min += Eigen::Vector2d(0, 1), d.objects[0].max += Eigen::Vector2d(0, 1);
  EXPECT_EQ(ReportCoastingTracks(d, {CoastingTrack({2.0, 0.0})}, s.latest, s.grid, On(), 2.0), 1);
  ASSERT_EQ(d.objects.size(), 2u);
  EXPECT_EQ(d.objects[1].id, 1);
}

// A 360-beam scan starting straight ahead: the thing at 2 m ahead lies on its last beams
// and its first ones (bearings -2..+2 degrees), and both are its support.
TEST(ObjectEvidenceTest, SupportAcrossTheStartOfAFullTurnIsWhole) {
  const auto full_turn = [](double t, bool thing) {
    LaserScan s;
    s.timestamp = t;
    s.start_angle = 0;
    s.angle_increment = M_PI / 180;
    s.max_range = 30.0f;
    s.ranges.assign(360, 5.0f);
    if (thing)
      for (int i : {358, 359, 0, 1, 2}) s.ranges[i] = 2.0f;
    return s;
  };
  OccupancyGridOptions go;
  go.resolution_m = 0.03;
  OccupancyGrid grid(go);
  for (int k = 0; k < 10; ++k) grid.InsertScan(full_turn(0.1 * k, false));
  const LaserScan latest = full_turn(1.0, true);
  grid.InsertScan(latest);
  MovingDetection d;
  ASSERT_EQ(ReportCoastingTracks(d, {CoastingTrack({2.0, 0.0})}, latest, grid, On(), 2.0), 1);
  EXPECT_NEAR(d.objects[0].centroid.y(), 0.0, 0.01);  // both sides of the start: centred
  EXPECT_LT(d.objects[0].min.y(), -0.05);
  EXPECT_GT(d.objects[0].max.y(), 0.05);
  ObjectEvidenceOptions o = On();
  o.coast_min_returns = 5;  // all five returns, two of them before the start
  d = {};
  EXPECT_EQ(ReportCoastingTracks(d, {CoastingTrack({2.0, 0.0})}, latest, grid, o, 2.0), 1);
}

TEST(ObjectEvidenceTest, ValidateNamesTheCoastField) {
  ObjectEvidenceOptions o;
  o.coast_min_fresh_fraction = 1.5;
  try {
    o.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coast_min_fresh_fraction"), std::string::npos) << e.what();
  }
  o = {};
  o.coast_report_s = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::grid
