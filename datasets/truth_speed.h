// The speed of each labelled person, so that a score can count only the people who move.
// The issue's held-out protocol reads "people moving at 0.3 m/s or more are found at 0.5 m
// in 90 % of the labelled scans"; `lookout track --gt-min-speed` scores that way.
//
// Where a label's speed comes from:
// - the ground truth's speed_mps column, when it has one (`lookout sim` writes it);
// - else the object's own labels: the same id in the scans within window_s / 2 before and
//   after it. The speed is the net distance from the first to the last of them, divided by
//   their time apart. It is measured in the log's odometry frame; laser-frame labels are
//   placed by their scan's laser pose. Odometry drifts little over a second. A net
//   distance does not count a person who turns on the spot or steps back and forth as
//   moving.
//   This needs ids that persist from scan to scan: an "id" column or one ending in "_id"
//   (person_id). A column ending in "_index" (leg_tracker's leg_index) numbers the labels
//   of each scan, and rows without an id column are numbered per scan. Neither tells one
//   person from another across scans. For such labels, link_m > 0 makes the objects:
//   each scan's labels closer than group_m are one (a person's legs: the scorer's
//   group_truths_m), at their mean. Such a group continues the nearest group of the
//   previous labelled scan when each is the other's nearest and they lie within link_m.
//   Every label of a group gets the group's speed. Without link_m, EstimateTruthSpeeds
//   throws for them.
// A label whose window spans less than min_span_fraction of window_s keeps NaN, "unknown".
// That happens to an object labelled in a scan or two, or where the log's timestamps do
// not increase. A score counts unknown speeds as moving: it leaves out only the people it
// knows to be slow.
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <vector>

#include "common/pose2d.h"
#include "datasets/laser_ground_truth.h"

namespace lookout::datasets {

struct TruthSpeedOptions {
  double window_s = 1.0;            // about one gait cycle: a leg's swing and stance average out
  double min_span_fraction = 0.5;   // of window_s; shorter spans leave the speed unknown
  double link_m = 0.0;              // > 0: labels without persistent ids are linked (above) [m]
  double group_m = 0.0;             // with link_m: a scan's labels this close are one object [m]

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

struct TruthSpeedReport {
  int64_t from_column = 0;  // labels whose speed the CSV gave
  int64_t estimated = 0;    // labels whose speed was estimated from their object's labels
  int64_t unknown = 0;      // labels left NaN
};

// True when the ground truth's ids follow one object across scans ("id", "*_id").
bool HasPersistentIds(const GroundTruth& gt);

// Fills the NaN speeds of `gt`, as above. stamps[k] and laser_poses[k] are scan k's time [s]
// and laser pose in the odometry frame. A label whose scan_index has no entry in them keeps
// NaN. Throws std::invalid_argument when speeds must be estimated, the ids do not persist
// (HasPersistentIds) and link_m is 0, naming the id column.
TruthSpeedReport EstimateTruthSpeeds(GroundTruth* gt, const std::vector<double>& stamps,
                                     const std::vector<Pose2D>& laser_poses, const TruthSpeedOptions& options);

}  // namespace lookout::datasets
