// The laser side in one object (SPEC §2-4): each scan is inserted into the occupancy grid,
// the moving objects are extracted from the laser's position (the line-of-sight shape test
// needs it), and, when tracking is on, their centroids feed the ObjectTracker. `lookout
// track`, `lookout bench grid` and the `run` laser source (tools/run/grid_laser_source)
// all drive the grid through it, so that the three see the same stages in the same order.
//
// Thread safety: one thread; the references it returns stay valid until the next Process.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "common/laser_scan.h"
#include "detect/grid/moving_object_detector.h"
#include "detect/grid/object_tracker.h"
#include "detect/grid/occupancy_grid.h"

namespace lookout::grid {

struct LaserPipelineOptions {
  OccupancyGridOptions grid;
  MovingObjectOptions objects;
  ObjectTrackerOptions tracker;
  // Track the objects here (ObjectTracker at each scan's time). The runtime tracks in its
  // own loop (pointing::RobotRuntime) and leaves this off; `track` scores the objects.
  bool track = false;

  // Throws std::invalid_argument naming the field (the components' Validate()).
  void Validate() const;
};

class LaserPipeline {
 public:
  explicit LaserPipeline(const LaserPipelineOptions& options);

  // Insert, detect (and track): one scan. Returns the scan's moving objects.
  const MovingDetection& Process(const LaserScan& scan);

  // Of the latest scan.
  const ScanInsertStats& insert_stats() const { return insert_stats_; }
  const MovingDetection& detection() const { return detection_; }
  std::vector<Eigen::Vector2d> Centroids() const;
  // Confirmed and tentative tracks (empty unless options.track).
  const std::vector<Track>& tracks() const { return tracker_.tracks(); }

  const OccupancyGrid& grid() const { return grid_; }
  const LaserPipelineOptions& options() const { return options_; }

 private:
  LaserPipelineOptions options_;
  OccupancyGrid grid_;
  MovingObjectDetector detector_;
  ObjectTracker tracker_;
  ScanInsertStats insert_stats_;
  MovingDetection detection_;
};

}  // namespace lookout::grid
