// Cluster-level evidence between the moving-object detector and what is reported (issue 19):
// on a real robot's laser one thing breaks into fragments, and walls smeared by odometry
// drift or seen at grazing incidence give "moving" clusters that never go anywhere.
//
// MergeFragments: objects whose extents (cell-centre boxes) lie within merge_distance_m of
// each other are one object when the merged box is at most merge_max_extent_m on its
// longer side (a person, not a wall); single linkage, in order of the objects.
// KeepMovingTracks: an object is reported only when the tracker's track that took it has
// moved consistently (Track::moving, object_tracker.h); its moving cells go with it.
// ReportCoastingTracks: a walker's track often goes a few scans without an object. Its
// stance leg stands still, so Eq. 3 calls its cells static, and the swing leg alone is
// too few cells at range (docs/GRID.md, "Walkers added to real logs"). The returns are
// still there, on the track's prediction, in cells the grid saw free within the last J
// scans. A wall's cells are never free, which is the difference from a ghost's track
// coasting along structure. Such a track (confirmed, moving, no centroid this scan, last
// measured at most coast_report_s ago) is reported as an object of those returns (coasted
// 1) when at least coast_min_returns of them lie within coast_radius_m of its prediction and
// no reported object lies within coast_clear_m of their centroid (one object a walker).
// The tracker is not fed the object, so the report ends coast_report_s after the last
// measurement.
//
// Thread safety: plain functions on the caller's data.
#pragma once

#include <vector>

#include "common/laser_scan.h"
#include "common/pose2d.h"
#include "detect/grid/moving_object.h"
#include "detect/grid/moving_object_detector.h"
#include "detect/grid/object_tracker.h"

namespace lookout::grid {

struct ObjectEvidenceOptions {
  // 0: no merging. Off by default: the simulated walkers' two legs are one cluster at
  // the 0.25 m clustering distance already, and the leg protocol (cluster distance 0.1 m)
  // scores legs, which a merge would join (docs/GRID.md, "Real logs, moving robot").
  double merge_distance_m = 0.0;
  double merge_max_extent_m = 0.8;  // a person seen from any side fits 0.8 m
  // Report only objects whose track moved consistently (the tracker's moving_min_*). On by
  // default since session 9, with track_motion_min_step_m: it changes nothing at 40 Hz or on
  // a static sensor and takes the ghosts of csail.log (docs/GRID.md).
  bool require_track_motion = true;
  // ... on the scans after which the laser moved at least this far since the previous scan
  // (SensorStep: its translation, or its rotation times 1 m); 0: on every scan. Ghosts from
  // pose error and parallax come with large steps between scans (csail.log: 0.5-1 m at
  // 1.5 Hz), not at 40 Hz (the simulated runs: 1-2 cm), where a walker's first 0.3 m would
  // be held back for nothing; a static sensor (the leg logs) never moves (docs/GRID.md).
  double track_motion_min_step_m = 0.05;  // 2.5 times the simulated runs' largest step
  // Coasting support (ReportCoastingTracks; 0: off): a moving track that no object took in
  // this scan is reported for up to this long after its last measurement, when the scan
  // has returns on its prediction in cells seen free moments ago. Measured (session 18,
  // docs/GRID.md "Coasting support"): recall of walkers added to real logs +0.03, of the
  // simulated scenarios up to +0.012, precision the same; 0.3 s is under one scan of
  // csail.log's 1.5 Hz, which it leaves as it was.
  double coast_report_s = 0.3;
  double coast_radius_m = 0.25;  // returns this close to the track's prediction support it
  // ... at least this many of them. 2 reports the simulated crowd's far walkers on two
  // returns, which the ground truth (3 beams) does not list: crowded precision 0.947.
  int coast_min_returns = 3;
  double coast_min_fresh_fraction = 0.5;  // ... and this share of all the returns that close
  double coast_clear_m = 0.3;    // no reported object's extent this close to the support's centroid

  // Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

// How far the laser moved from `from` to `to`: the larger of its translation and its
// rotation (radians) times 1 m (a point 1 m ahead moves about that far).
double SensorStep(const Pose2D& from, const Pose2D& to);

// Merges fragments in place (ids renumbered 0, 1, ...); returns how many objects were
// merged into others.
int MergeFragments(std::vector<MovingObject>& objects, double merge_distance_m, double merge_max_extent_m);

// Keeps the objects whose track (by Track::measurement_index of the latest Update over the
// objects' centroids, in order) is moving, with the moving cells within `cell_margin_m` of
// their extents; ids renumbered. Returns how many objects were held back.
int KeepMovingTracks(MovingDetection& detection, const std::vector<Track>& tracks, double cell_margin_m,
                     const OccupancyGrid& grid);

// Adds the objects and their cells to `detection` (ids continue); returns how many.
// `tracks` are the tracker's after this scan's Update, `accel_noise` its option.
int ReportCoastingTracks(MovingDetection& detection, const std::vector<Track>& tracks, const LaserScan& scan,
                         const OccupancyGrid& grid, const ObjectEvidenceOptions& options, double accel_noise);

}  // namespace lookout::grid
