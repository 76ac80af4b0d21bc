#include "detect/grid/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "detect/grid/moving_object_detector.h"

namespace lookout::grid {
namespace {

OccupancyGridOptions SmallGrid() {
  OccupancyGridOptions o;
  o.origin_x_m = -5;
  o.origin_y_m = -5;
  o.width_m = 10;
  o.height_m = 10;
  return o;
}

// Beams from the origin towards +x over +-30 deg, all ending on the wall x = 3.
LaserScan WallScan(int beams = 61) {
  LaserScan s;
  s.start_angle = -M_PI / 6;
  s.angle_increment = (M_PI / 3) / (beams - 1);
  s.max_range = 30;
  for (int i = 0; i < beams; ++i) s.ranges.push_back(static_cast<float>(3.0 / std::cos(s.Angle(i))));
  return s;
}

LaserScan SingleBeam(float range) {
  LaserScan s;
  s.max_range = 30;
  s.ranges = {range};
  return s;
}

}  // namespace

TEST(OccupancyGridTest, LogOddsAndProbabilityRoundTrip) {
  for (double p : {0.1, 0.3, 0.5, 0.7, 0.95})
    EXPECT_NEAR(OccupancyGrid::ProbabilityFromLogOdds(OccupancyGrid::LogOddsFromProbability(p)), p, 1e-12);
  const OccupancyGrid grid(SmallGrid());
  EXPECT_EQ(grid.Probability({10, 10}), 0.5);  // unknown
}

TEST(OccupancyGridTest, WallSeenByThousandScansSaturatesAndIsNeverMoving) {
  OccupancyGrid grid(SmallGrid());
  MovingObjectDetector detector({});
  const LaserScan scan = WallScan();
  for (int k = 0; k < 1000; ++k) {
    grid.InsertScan(scan);
    const auto det = detector.Detect(grid);
    ASSERT_TRUE(det.moving_cells.empty()) << "scan " << k;
    ASSERT_TRUE(det.objects.empty());
  }
  const CellIndex wall = grid.WorldToCell({3.0 + 0.001, 0.0});
  EXPECT_EQ(grid.QuantizedLogOdds(wall), grid.MaxLogOdds());
  EXPECT_GT(grid.Probability(wall), 0.9);
  const CellIndex free = grid.WorldToCell({1.5, 0.0});
  EXPECT_EQ(grid.QuantizedLogOdds(free), grid.MinLogOdds());
  EXPECT_EQ(grid.CountersAt(wall).occupied, grid.options().history_scans);
  EXPECT_EQ(grid.CountersAt(wall).free, 0);
}

TEST(OccupancyGridTest, CountersForgetObservationsOlderThanJScans) {
  auto o = SmallGrid();
  o.history_scans = 5;
  OccupancyGrid grid(o);
  const CellIndex c = grid.WorldToCell({1.0, 0.0});
  grid.InsertScan(SingleBeam(1.0f + 0.005f));  // c hit
  EXPECT_EQ(grid.CountersAt(c).occupied, 1);
  for (int k = 1; k <= 3; ++k) grid.InsertScan(SingleBeam(2.0f));  // c crossed: free
  EXPECT_EQ(grid.CountersAt(c).free, 3);
  EXPECT_EQ(grid.CountersAt(c).occupied, 1);
  // Scans that do not observe c (pointing away) age its history without changing it.
  LaserScan away = SingleBeam(2.0f);
  away.start_angle = M_PI;
  grid.InsertScan(away);  // scan 5: the hit is 4 scans old, still inside J = 5
  EXPECT_EQ(grid.CountersAt(c).occupied, 1);
  grid.InsertScan(away);  // scan 6: the hit is 5 scans old: forgotten
  EXPECT_EQ(grid.CountersAt(c).occupied, 0);
  EXPECT_EQ(grid.CountersAt(c).free, 3);
  for (int k = 0; k < 3; ++k) grid.InsertScan(away);
  EXPECT_EQ(grid.CountersAt(c).free, 0);
  // Long gaps (past the stamp sweep period) still read as empty, then count afresh.
  for (int k = 0; k < 300; ++k) grid.InsertScan(away);
  EXPECT_EQ(grid.CountersAt(c).free, 0);
  grid.InsertScan(SingleBeam(2.0f));
  EXPECT_EQ(grid.CountersAt(c).free, 1);
  EXPECT_EQ(grid.CountersAt(c).occupied, 0);
}

TEST(OccupancyGridTest, EachCellChangesOncePerScanHitsFirst) {
  OccupancyGrid grid(SmallGrid());
  // Two beams along +x: one ends at 1.0 m, the other crosses that cell to 2.0 m.
  LaserScan s;
  s.max_range = 30;
  s.angle_increment = 1e-6;
  s.ranges = {1.005f, 2.0f, 2.0f};
  grid.InsertScan(s);
  const CellIndex c = grid.WorldToCell({1.005, 0.0});
  EXPECT_EQ(grid.QuantizedLogOdds(c), grid.HitDelta());
  EXPECT_EQ(grid.CountersAt(c).occupied, 1);
  EXPECT_EQ(grid.CountersAt(c).free, 0);
  const CellIndex f = grid.WorldToCell({0.5, 0.0});
  EXPECT_EQ(grid.QuantizedLogOdds(f), grid.MissDelta());  // once, not three times
  EXPECT_EQ(grid.HitCells().size(), 2u);  // the 1 m cell and the shared 2 m cell
}

TEST(OccupancyGridTest, InvalidAndNoReturnBeamsFollowTheSpec) {
  auto o = SmallGrid();
  o.no_return_clearing_m = 2.0;
  OccupancyGrid grid(o);
  LaserScan s;
  s.max_range = 4;
  s.min_range = 0.1f;
  s.start_angle = 0;
  s.angle_increment = M_PI / 2;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  s.ranges = {inf, nan, -1.0f, 0.05f, 4.0f};  // no return, invalid x3, at max range
  const auto st = grid.InsertScan(s);
  EXPECT_EQ(st.no_return, 2);
  EXPECT_EQ(st.invalid, 3);
  EXPECT_EQ(st.hits, 0);
  EXPECT_TRUE(grid.HitCells().empty());
  EXPECT_LT(grid.QuantizedLogOdds(grid.WorldToCell({1.9, 0.005})), 0);  // cleared to 2 m
  EXPECT_EQ(grid.QuantizedLogOdds(grid.WorldToCell({2.5, 0.005})), 0);  // not beyond
  EXPECT_EQ(grid.QuantizedLogOdds(grid.WorldToCell({0.005, 1.0})), 0);  // invalid: nothing
}

TEST(OccupancyGridTest, PosesAndEndpointsOutsideTheMapAreCountedNotFatal) {
  OccupancyGrid grid(SmallGrid());
  LaserScan s = WallScan();
  s.laser_pose = {50.0, 0.0, 0.0};
  EXPECT_TRUE(grid.InsertScan(s).pose_outside_map);
  s.laser_pose = {0.0, 0.0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_TRUE(grid.InsertScan(s).pose_outside_map);
  LaserScan far = SingleBeam(20.0f);  // ends outside the 10 m grid
  const auto st = grid.InsertScan(far);
  EXPECT_EQ(st.endpoints_outside_map, 1);
  EXPECT_TRUE(grid.HitCells().empty());
  EXPECT_LT(grid.QuantizedLogOdds(grid.WorldToCell({4.99, 0.0})), 0);  // cleared to the border
}

TEST(OccupancyGridTest, AllocatesTilesOnFirstTouchWithinSixBytesPerCell) {
  OccupancyGrid grid(SmallGrid());
  EXPECT_EQ(grid.AllocatedCells(), 0u);
  grid.InsertScan(WallScan());
  EXPECT_GT(grid.AllocatedTiles(), 0u);
  EXPECT_LT(grid.AllocatedTiles(), 40u);  // a 3 m fan, not the 10 m x 10 m grid (256 tiles)
  // 2.25 bytes a cell in the tiles; the counters' tables are fixed (about 0.4 MB), a few
  // tenths of a byte a cell even for this small fan.
  EXPECT_LE(static_cast<double>(grid.BytesAllocated()) / grid.AllocatedCells(), 6.0);
  EXPECT_GE(static_cast<double>(grid.BytesAllocated()) / grid.AllocatedCells(), 2.25);
}

TEST(OccupancyGridTest, OptionsNameTheBadField) {
  auto o = SmallGrid();
  o.resolution_m = 0;
  try {
    OccupancyGrid g(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution_m"), std::string::npos);
  }
  o = SmallGrid();
  o.history_scans = 17;
  EXPECT_THROW(OccupancyGrid g(o), std::invalid_argument);
  o = SmallGrid();
  o.p_occ = 0.4;
  EXPECT_THROW(OccupancyGrid g(o), std::invalid_argument);
  // 1 km x 1 km at 1 cm is 1e10 cells: more than the 32-bit cell keys can name.
  o = SmallGrid();
  o.width_m = o.height_m = 1000.0;
  try {
    OccupancyGrid g(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2^32 cells"), std::string::npos) << e.what();
  }
}

}  // namespace lookout::grid
