// Cluster-level evidence between the moving-object detector and what is reported (issue 19):
// on a real robot's laser one thing breaks into fragments, and walls smeared by odometry
// drift or seen at grazing incidence give "moving" clusters that never go anywhere.
//
// MergeFragments: objects whose extents (cell-centre boxes) lie within merge_distance_m of
// each other are one object when the merged box is at most merge_max_extent_m on its
// longer side (a person, not a wall); single linkage, in order of the objects.
// KeepMovingTracks: an object is reported only when the tracker's track that took it has
// moved consistently (Track::moving, object_tracker.h); its moving cells go with it.
//
// Thread safety: plain functions on the caller's data.
#pragma once

#include <vector>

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
  // Report only objects whose track moved consistently (the tracker's moving_min_*).
  bool require_track_motion = false;

  // Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

// Merges fragments in place (ids renumbered 0, 1, ...); returns how many objects were
// merged into others.
int MergeFragments(std::vector<MovingObject>& objects, double merge_distance_m, double merge_max_extent_m);

// Keeps the objects whose track (by Track::measurement_index of the latest Update over the
// objects' centroids, in order) is moving, with the moving cells within `cell_margin_m` of
// their extents; ids renumbered. Returns how many objects were held back.
int KeepMovingTracks(MovingDetection& detection, const std::vector<Track>& tracks, double cell_margin_m,
                     const OccupancyGrid& grid);

}  // namespace lookout::grid
