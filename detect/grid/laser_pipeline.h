// The laser side in one object (SPEC §2-4): the robot's own body is dropped from each scan
// (self_filter.h; when boxes are given), each scan's pose is corrected by the scan
// matcher (scan_matcher.h; when scan_matching), the scan is inserted into the occupancy grid,
// the moving objects are extracted from the laser's position (the line-of-sight shape test
// needs it), fragments are merged and, when tracking or require_track_motion is on, their
// centroids feed the ObjectTracker; with require_track_motion only the objects of tracks
// that moved consistently are reported (object_evidence.h), on the scans after which the
// laser moved at least track_motion_min_step_m. `lookout
// track`, `lookout bench grid` and the `run` laser source (tools/run/grid_laser_source)
// all drive the grid through it, so that the three see the same stages in the same order.
//
// Thread safety: one thread; the references it returns stay valid until the next Process.
#pragma once

#include <Eigen/Core>

#include <deque>
#include <memory>
#include <unordered_map>
#include <optional>
#include <vector>

#include "common/laser_scan.h"
#include "detect/grid/leg_classifier.h"
#include "detect/grid/moving_object_detector.h"
#include "detect/grid/object_evidence.h"
#include "detect/grid/object_tracker.h"
#include "detect/grid/occupancy_grid.h"
#include "detect/grid/scan_matcher.h"
#include "detect/grid/self_filter.h"

namespace lookout::grid {

// Person-likeness from the laser segments (leg_features.h, leg_classifier.h), when a model
// is given: every scan is cut into segments, each scored; a moving object's person_score is
// the highest score of the segments on it (centroid within same_object_m of its extent).
// With add_legs (docs/GRID.md, "Leg classifier"), a segment that no object covers is
// reported as a moving object (MovingObject::from_legs) by three rules, on chains of
// segments (each within track_gate_m of one of the last memory_s, scores down to the
// decision threshold + chain_score_offset; leg-like = score >= the decision threshold):
//  1. stance leg: a leg-like segment within reach_m of an object of the detector reported in
//     the last memory_s (this scan included), min_free_fraction of its returns in cells
//     observed free in the last J scans (something moved there), not on long-lived
//     structure: the leg a walker stands on for half the gait cycle, static by Eq. 3;
//  2. leg-like walker: a chain that has travelled min_travel_m from where it began (then
//     it must travel again to be re-armed), not on structure: a walker Eq. 3 misses
//     (receding along the line of sight, or walking from the first scan on);
//  3. a person who stopped: a chain started by rule 1, 2 or (detector_chains) by a
//     person-like object of the detector not on structure stays reported for track_max_s
//     after that start (0: no limit), on structure too when it stood there already (a
//     person standing turns into "structure" in place), not when it steps onto it.
// Long-lived structure: a segment most of whose returns lie in structure_bin_m bins (or
// their 8 neighbours) hit in at least structure_min_fraction of the recent scans
// (exponential memory of structure_memory_s; 0: no test), the online form of the
// static-structure bins of docs/GRID.md's real-log table.
struct PersonLegOptions {
  std::shared_ptr<const LegModel> model;  // null: off
  bool add_legs = true;
  double reach_m = 0.6;          // a walker's stride: stance leg to the swing leg's object
  double memory_s = 0.5;         // half a gait cycle
  double same_object_m = 0.1;    // a segment this close to an object's extent is on it
  double min_free_fraction = 0.5;  // of its returns in cells observed free in the last J scans (0: no test)
  double track_gate_m = 0.3;     // chains: the next segment this close (0: no chains, rule 1 only)
  double track_max_s = 5.0;      // rule 3: at most this long after the chain's start (0: no limit)
  double chain_score_offset = -1.0;  // a chain continues on scores >= decision threshold + this (<= 0)
  double min_travel_m = 0.3;     // a chain of leg-like segments this far from its start is a person (0: off)
  // Long-lived structure (a chair leg, a table leg), above.
  double structure_min_fraction = 0.5;
  double structure_memory_s = 5.0;
  double structure_bin_m = 0.05;
  bool detector_chains = true;
  double travel_min_free_fraction = 0.0;  // rule 2 also asks this fraction of returns on cells seen free
  double max_range_m = 0.0;      // segments farther from the laser are not scored (0: all)

  void Validate() const;  // throws std::invalid_argument naming the field and value
};

struct LaserPipelineOptions {
  OccupancyGridOptions grid;
  MovingObjectOptions objects;
  ObjectTrackerOptions tracker;
  // Track the objects here (ObjectTracker at each scan's time). The runtime tracks in its
  // own loop (pointing::RobotRuntime) and leaves this off; `track` scores the objects.
  bool track = false;
  PersonLegOptions legs;
  // Correct each scan's odometry pose against the map before the grid update (issue 19):
  // on real robots odometry drift smears walls into "moving" cells. A static sensor is
  // never moved (the matcher's motion filter). Off: the scans' poses as given.
  bool scan_matching = true;
  ScanMatcherOptions matcher;
  ObjectEvidenceOptions evidence;
  // Returns of the robot's own body (laser-frame boxes) become invalid readings before the
  // matcher, the grid and the detector see the scan. Empty: off.
  SelfFilterOptions self_filter;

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
  // The latest scan's segments (with features) when options.legs.model is set, and their
  // scores (same order).
  const std::vector<LaserSegment>& segments() const { return segments_; }
  const std::vector<float>& segment_scores() const { return segment_scores_; }
  int legs_added() const { return legs_added_; }  // objects the leg rule added this scan
  // Confirmed and tentative tracks (empty unless options.track).
  const std::vector<Track>& tracks() const { return options_.track ? tracker_.tracks() : no_tracks_; }
  // Objects of the latest scan merged into others / held back for want of consistent motion.
  int merged() const { return merged_; }
  int held_back() const { return held_back_; }
  // Objects of the latest scan reported on a moving track's coast (ReportCoastingTracks).
  int coasted() const { return coasted_; }
  // Returns of the latest scan inside the self filter's boxes (made invalid readings).
  int self_filtered() const { return self_filtered_; }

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
  int merged_ = 0, held_back_ = 0, self_filtered_ = 0, coasted_ = 0;
  Pose2D previous_laser_;  // the previous scan's corrected laser pose (track_motion_min_step_m)
  bool has_previous_ = false;
  MovingDetection detection_;
  void ApplyLegs(const LaserScan& scan);
  std::vector<LaserSegment> segments_;
  std::vector<float> segment_scores_;
  std::vector<double> free_fraction_;
  std::vector<signed char> structure_;  // per segment: 1 on structure, 0 not, -1 not asked yet
  // Per structure bin: the decayed count of scans that hit it, and when it was last updated.
  std::unordered_map<int64_t, std::pair<double, double>> structure_hits_;
  double structure_scans_ = 0, structure_t_ = -1;
  int structure_prune_ = 0;
  // Where the detector's moving objects were in the last memory_s seconds: (time, centroid).
  std::deque<std::pair<double, Eigen::Vector2d>> anchors_;
  // Person-like objects of the last memory_s: where, when last seen, and when the
  // detector last reported the person (the chain's clock for track_max_s).
  // Also the leg-like segments not reported (yet): where each chain began and whether it
  // has travelled min_travel_m from there.
  struct LegTrack {
    Eigen::Vector2d position{0, 0};
    double seen = 0, since = 0;
    bool reported = false;
    Eigen::Vector2d origin{0, 0};
    bool travelled = false;
    bool structure = false;  // its latest segment lies on long-lived structure
  };
  std::vector<LegTrack> leg_tracks_;
  int legs_added_ = 0;
};

}  // namespace lookout::grid
