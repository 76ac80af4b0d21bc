// The laser side in one object (SPEC §2-4): each scan's pose is corrected by the scan
// matcher (scan_matcher.h; when scan_matching), the scan is inserted into the occupancy grid,
// the moving objects are extracted from the laser's position (the line-of-sight shape test
// needs it), fragments are merged and, when tracking or require_track_motion is on, their
// centroids feed the ObjectTracker; with require_track_motion only the objects of tracks
// that moved consistently are reported (object_evidence.h). `lookout
// track`, `lookout bench grid` and the `run` laser source (tools/run/grid_laser_source)
// all drive the grid through it, so that the three see the same stages in the same order.
//
// Thread safety: one thread; the references it returns stay valid until the next Process.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <vector>

#include "common/laser_scan.h"
#include "detect/grid/moving_object_detector.h"
#include "detect/grid/object_evidence.h"
#include "detect/grid/object_tracker.h"
#include "detect/grid/occupancy_grid.h"
#include "detect/grid/scan_matcher.h"

namespace lookout::grid {

struct LaserPipelineOptions {
  OccupancyGridOptions grid;
  MovingObjectOptions objects;
  ObjectTrackerOptions tracker;
  // Track the objects here (ObjectTracker at each scan's time). The runtime tracks in its
  // own loop (pointing::RobotRuntime) and leaves this off; `track` scores the objects.
  bool track = false;
  // Correct each scan's odometry pose against the map before the grid update (issue 19):
  // on real robots odometry drift smears walls into "moving" cells. A static sensor is
  // never moved (the matcher's motion filter). Off: the scans' poses as given.
  bool scan_matching = true;
  ScanMatcherOptions matcher;
  ObjectEvidenceOptions evidence;

  // Throws std::invalid_argument naming the field (the components' Validate()).
  void Validate() const;
};

class LaserPipeline {
 public:
  explicit LaserPipeline(const LaserPipelineOptions& options);

  // Correct, insert, detect (and track): one scan, its poses odometry. Returns the scan's
  // moving objects (map frame: odometry moved by correction()).
  const MovingDetection& Process(const LaserScan& scan);

  // Of the latest scan.
  const ScanInsertStats& insert_stats() const { return insert_stats_; }
  const MovingDetection& detection() const { return detection_; }
  // The latest scan's corrected poses (its own poses when scan matching is off), what the
  // grid, the tracker and the pointing geometry use.
  const Pose2D& laser_pose() const { return scan_.laser_pose; }
  const Pose2D& robot_pose() const { return scan_.robot_pose; }
  // map <- odometry after the latest scan (identity when scan matching is off); points
  // given in the scans' odometry frame (ground truth) map through it.
  Pose2D correction() const { return matcher_ ? matcher_->correction() : Pose2D{}; }
  // The latest scan's match (default when scan matching is off).
  const ScanMatchResult& match() const { return match_; }
  std::vector<Eigen::Vector2d> Centroids() const;
  // Confirmed and tentative tracks (empty unless options.track).
  const std::vector<Track>& tracks() const { return options_.track ? tracker_.tracks() : no_tracks_; }
  // Objects of the latest scan merged into others / held back for want of consistent motion.
  int merged() const { return merged_; }
  int held_back() const { return held_back_; }

  const OccupancyGrid& grid() const { return grid_; }
  const LaserPipelineOptions& options() const { return options_; }

 private:
  LaserPipelineOptions options_;
  OccupancyGrid grid_;
  MovingObjectDetector detector_;
  ObjectTracker tracker_;
  std::optional<ScanMatcher> matcher_;
  LaserScan scan_;  // the latest scan, corrected
  ScanMatchResult match_;
  ScanInsertStats insert_stats_;
  std::vector<Track> no_tracks_;
  int merged_ = 0, held_back_ = 0;
  MovingDetection detection_;
};

}  // namespace lookout::grid
