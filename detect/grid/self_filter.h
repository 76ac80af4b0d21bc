// The robot's own body in its laser's scans: a bumper, a mast or a wheel at the edge of the
// field of view returns ranges that move with the sensor. On a moving robot the grid sees
// those cells occupied at a new place every scan and Eq. 3 calls them moving; the camera
// would be pointed at the robot itself (docs/GRID.md, "Self filter": negative_2.bag).
//
// ApplySelfFilter drops them before anything else sees the scan (the scan matcher, the grid,
// the detector, the leg classifier): every return that lies inside one of the boxes, given
// in the laser frame (x ahead, y to the left, metres), becomes an invalid reading (NaN), so
// that its beam casts no ray at all. That is what it says of the world: nothing, the body
// hides what lies behind it. No-return beams and returns outside the boxes are untouched,
// as in ROS laser_filters' LaserScanBoxFilter.
//
// SelfMaskEstimator finds the boxes from a log of the robot moving: a laser-frame cell
// that is hit in most of the scans taken while the sensor moved is the body, since the
// world's returns move through the laser frame when the sensor does. While the sensor
// stands still every wall is fixed in the laser frame too, so those scans are not counted.
// Its boxes are a suggestion to check (`lookout track --estimate-self-mask`), not applied
// on their own.
//
// Thread safety: ApplySelfFilter is a pure function; SelfMaskEstimator is one thread's.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/laser_scan.h"

namespace lookout::grid {

struct LaserBox {  // laser frame [m]; x_min < x_max, y_min < y_max
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;
  bool Contains(double x, double y) const { return x >= x_min && x <= x_max && y >= y_min && y <= y_max; }
};

struct SelfFilterOptions {
  std::vector<LaserBox> boxes;  // empty: off
  // Throws std::invalid_argument naming the field (SelfFilterOptions.boxes[i].x_max ...) and value.
  void Validate() const;
};

// Marks every return inside one of the boxes invalid (NaN); returns how many it marked.
int ApplySelfFilter(const SelfFilterOptions& options, LaserScan* scan);

// "x0,y0,x1,y1" (the command line's and the YAML's form); throws std::invalid_argument
// naming `what` when it is not four numbers with x0 < x1 and y0 < y1.
LaserBox ParseLaserBox(const std::string& text, const std::string& what);
// The two written forms, shortest round-trip numbers: "x0,y0,x1,y1" (the flag's, what
// ParseLaserBox reads) and "[[x0, y0, x1, y1], ...]" (laser.self_boxes' YAML flow; "[]").
std::string LaserBoxText(const LaserBox& box);
std::string LaserBoxesFlow(const std::vector<LaserBox>& boxes);

struct SelfMaskEstimateOptions {
  double cell_m = 0.05;        // laser-frame histogram cell
  double max_range_m = 2.0;    // the body is near; farther cells are never candidates
  double min_fraction = 0.5;   // of the moving scans a cell must be hit in
  double min_step_m = 0.02;    // a scan counts as moving after a laser step of this ...
  double min_turn_rad = 0.02;  // ... or a turn of this since the last scan that counted
  double margin_m = 0.05;      // each box grows by this on every side (range noise)
  void Validate() const;       // throws std::invalid_argument naming the field
};

class SelfMaskEstimator {
 public:
  explicit SelfMaskEstimator(const SelfMaskEstimateOptions& options = {});
  // One scan's ranges, seen from `laser_pose`: the best estimate there is (the scan
  // matcher's where it ran; the scan's own pose may be odometry, or nothing at all).
  void Add(const LaserScan& scan, const Pose2D& laser_pose);
  // The boxes around the connected groups of body cells (empty when no scan moved).
  std::vector<LaserBox> Boxes() const;
  int moving_scans() const { return moving_scans_; }

 private:
  SelfMaskEstimateOptions options_;
  std::map<std::pair<int, int>, int> hits_;  // laser-frame cell -> moving scans that hit it
  int moving_scans_ = 0;
  bool has_previous_ = false;
  Pose2D previous_;
};

}  // namespace lookout::grid
