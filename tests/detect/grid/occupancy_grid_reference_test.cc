// The optimised OccupancyGrid against the plain reference (reference_occupancy_grid.h):
// after every scan of simulated and random sequences, the observable state must be the
// same: stats, HitCells (in order), ObservedOccupiedCells (as a set), and the log-odds
// and counters of every cell either grid has touched.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include "datasets/simulator.h"
#include "detect/grid/occupancy_grid.h"
#include "tests/detect/grid/reference_occupancy_grid.h"

namespace lookout::grid {
namespace {

using testing_ref::ReferenceOccupancyGrid;

std::vector<std::pair<int, int>> Sorted(const std::vector<CellIndex>& cells) {
  std::vector<std::pair<int, int>> v;
  for (const CellIndex& c : cells) v.emplace_back(c.x, c.y);
  std::sort(v.begin(), v.end());
  return v;
}

void ExpectSameCell(const OccupancyGrid& grid, const ReferenceOccupancyGrid& ref, CellIndex c,
                    int scan) {
  ASSERT_EQ(grid.QuantizedLogOdds(c), ref.QuantizedLogOdds(c))
      << "scan " << scan << " cell " << c.x << "," << c.y;
  const auto a = grid.CountersAt(c), b = ref.CountersAt(c);
  ASSERT_EQ(a.free, b.free) << "scan " << scan << " cell " << c.x << "," << c.y;
  ASSERT_EQ(a.occupied, b.occupied) << "scan " << scan << " cell " << c.x << "," << c.y;
}

// What a sequence exercised, so that the tests know they covered every rule.
struct Coverage {
  int pose_outside = 0, endpoints_outside = 0, no_return = 0, invalid = 0, observed_occupied = 0;
  int64_t tiles_jumped = 0;  // the walk's jumps over tiles wholly at the clamp
};

// Inserts one scan into both and compares; every cell of the grid when `all_cells`, the
// cells the reference has touched when `touched_cells`.
void InsertAndCompare(OccupancyGrid& grid, ReferenceOccupancyGrid& ref, const LaserScan& scan,
                      int index, bool all_cells, bool touched_cells, Coverage& cov) {
  const ScanInsertStats a = grid.InsertScan(scan), b = ref.InsertScan(scan);
  cov.pose_outside += b.pose_outside_map;
  cov.endpoints_outside += b.endpoints_outside_map;
  cov.no_return += b.no_return;
  cov.invalid += b.invalid;
  cov.observed_occupied += static_cast<int>(ref.ObservedOccupiedCells().size());
  cov.tiles_jumped += a.tiles_jumped;
  ASSERT_EQ(std::tie(a.beams, a.hits, a.no_return, a.invalid, a.endpoints_outside_map,
                     a.pose_outside_map, a.cells_visited),
            std::tie(b.beams, b.hits, b.no_return, b.invalid, b.endpoints_outside_map,
                     b.pose_outside_map, b.cells_visited))
      << "scan " << index;
  ASSERT_EQ(grid.HitCells(), ref.HitCells()) << "scan " << index;
  ASSERT_EQ(Sorted(grid.ObservedOccupiedCells()), Sorted(ref.ObservedOccupiedCells()))
      << "scan " << index;
  if (all_cells) {
    for (int y = -1; y <= grid.height_cells(); ++y)
      for (int x = -1; x <= grid.width_cells(); ++x) ExpectSameCell(grid, ref, {x, y}, index);
  } else if (touched_cells) {
    for (const CellIndex& c : ref.TouchedCells()) ExpectSameCell(grid, ref, c, index);
  }
}

// A scan of `beams` beams from `pose` with ranges drawn to exercise every beam rule.
LaserScan RandomScan(std::mt19937_64& rng, const Pose2D& pose, int beams, double max_range) {
  LaserScan s;
  s.laser_pose = pose;
  s.start_angle = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
  s.angle_increment = std::uniform_real_distribution<double>(0.0, 0.05)(rng);
  s.min_range = 0.05f;
  s.max_range = static_cast<float>(max_range);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < beams; ++i) {
    const double p = u(rng);
    float r;
    if (p < 0.05) r = std::numeric_limits<float>::quiet_NaN();
    else if (p < 0.10) r = std::numeric_limits<float>::infinity();
    else if (p < 0.13) r = static_cast<float>(max_range);  // no return
    else if (p < 0.16) r = -1.0f;
    else if (p < 0.19) r = 0.01f;  // below min range: invalid
    else if (p < 0.25) r = static_cast<float>(u(rng) * 0.1 + 0.05);  // a cell or two
    else r = static_cast<float>(u(rng) * max_range);
    s.ranges.push_back(r);
  }
  return s;
}

}  // namespace

TEST(OccupancyGridReferenceTest, RandomScansMatchThePlainRulesCellForCell) {
  std::mt19937_64 rng(7);
  for (int history : {16, 5, 1}) {
    OccupancyGridOptions o;
    o.origin_x_m = -2.0;
    o.origin_y_m = -1.5;
    o.width_m = 4.0;
    o.height_m = 3.0;
    o.resolution_m = 0.02;
    o.history_scans = history;
    o.no_return_clearing_m = 1.5;
    o.invalid_clearing_m = history == 5 ? 0.3 : 0.0;
    o.collect_observed_occupied = true;
    OccupancyGrid grid(o);
    ReferenceOccupancyGrid ref(o);
    Coverage cov;
    std::uniform_real_distribution<double> px(-2.3, 2.3), py(-1.8, 1.8), pa(-M_PI, M_PI);
    // Long enough to wrap the 8-bit stamps several times; some scans see a far corner
    // only, some are skipped (pose outside), some stretches leave most tiles untouched
    // for more than the sweep periods.
    for (int k = 0; k < 900; ++k) {
      Pose2D pose{px(rng), py(rng), pa(rng)};
      if (k % 300 > 150) pose = {1.8, 1.3, 0.0};  // a corner: the rest of the grid idles
      const LaserScan scan = RandomScan(rng, pose, k % 7 == 0 ? 0 : 40, 6.0);
      ASSERT_NO_FATAL_FAILURE(InsertAndCompare(grid, ref, scan, k, k % 97 == 0, k % 3 == 0, cov));
    }
    ASSERT_NO_FATAL_FAILURE(
        InsertAndCompare(grid, ref, RandomScan(rng, {0, 0, 0}, 40, 6.0), -1, true, true, cov));
    EXPECT_GT(cov.pose_outside, 0);
    EXPECT_GT(cov.endpoints_outside, 0);
    EXPECT_GT(cov.no_return, 0);
    EXPECT_GT(cov.invalid, 0);
    EXPECT_GT(cov.observed_occupied, 0);
  }
}

TEST(OccupancyGridReferenceTest, SimulatedMovingRobotMatchesThePlainRules) {
  datasets::SimulatorOptions sim;
  sim.scenario = datasets::ScenarioKind::kLoop;
  sim.duration_s = 2.5;
  const auto scans = datasets::Simulate(sim);
  ASSERT_GT(scans.size(), 64u);  // past one sweep
  // The paper's map at 5 cm, and a 12 m x 8 m window of it that the robot leaves and
  // that many endpoints fall outside of.
  OccupancyGridOptions full;
  full.resolution_m = 0.05;
  // A window of the map placed relative to the robot's start.
  const auto window_of = [&](double resolution, double w, double h, double left, double below) {
    OccupancyGridOptions o = full;
    o.resolution_m = resolution;
    o.width_m = w;
    o.height_m = h;
    o.origin_x_m = scans.front().scan.laser_pose.x - left;
    o.origin_y_m = scans.front().scan.laser_pose.y - below;
    return o;
  };
  OccupancyGridOptions window = window_of(0.02, 12.0, 8.0, 6.0, 7.0);
  window.collect_observed_occupied = true;
  // The 1 cm cells near the robot: tiles there are soon wholly at the lower clamp, and the
  // rays jump over them.
  const OccupancyGridOptions fine = window_of(0.01, 6.0, 6.0, 3.0, 3.0);
  for (const auto& o : {full, window, fine}) {
    OccupancyGrid grid(o);
    ReferenceOccupancyGrid ref(o);
    Coverage cov;
    for (size_t k = 0; k < scans.size(); ++k)
      ASSERT_NO_FATAL_FAILURE(InsertAndCompare(grid, ref, scans[k].scan, static_cast<int>(k),
                                               false, k % 8 == 0 || k + 1 == scans.size(), cov));
    EXPECT_GT(cov.no_return + cov.invalid, 0);
    if (o.collect_observed_occupied) {
      EXPECT_GT(cov.endpoints_outside, 0);
    }
    if (o.resolution_m == 0.01) {
      EXPECT_GT(cov.tiles_jumped, 100);
    }
  }
}

}  // namespace lookout::grid
