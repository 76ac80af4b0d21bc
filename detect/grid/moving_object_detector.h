// Moving cells and moving objects of SPEC §3, computed on an OccupancyGrid after each scan.
//
// A candidate cell is moving when sigma > N * mu and OG > 0.5 (Eq. 3, on the grid after
// scan k). Candidates are either the cells hit by the latest scan (kHitOnly) or, in
// addition, the cells the latest scan crossed free that are still OG > 0.5 (kAllObserved,
// the literal "all cells with OG > 0.5" among the cells that scan observed; requires the
// grid option collect_observed_occupied). A moving cell with a static occupied cell within
// static_neighbour_radius cells (Chebyshev; 1 = the 8 neighbours) is re-labelled static.
// What counts as a "static occupied" neighbour is static_rule:
//   kConfident:  OG > 0.5, not Eq. 3-moving, OG >= static_min_probability and
//                sigma <= static_max_free (with 0.5 and -1: SPEC §3 read literally);
//   kPersistent: OG > 0.5, not Eq. 3-moving and observed occupied in at least
//                static_min_occupied of the last J scans (long-lived structure: a walker's
//                cells are hit in a few scans only, so they never veto the walker);
//   kEither:     either of the two (measured best, docs/GRID.md).
// Remaining moving cells closer than cluster_distance_m are one object (single linkage);
// objects under min_cells are dropped, except (hysteresis, when track_gate_m > 0) objects of
// at least track_min_cells whose centroid lies within track_gate_m of an object reported
// for the previous scan: a walker seen by few moving cells in one scan stays found, while
// isolated noise still needs min_cells to start an object.
// Track-before-detect continuation (when continue_gate_m > 0): an object of the previous
// scan that no cluster of this scan continues (none within track_gate_m of its predicted
// position) is continued by the latest scan's hit cells within continue_gate_m of that
// position that are occupied, not static themselves and have no static neighbour (the
// same rule as above), when there are at least track_min_cells of them, for at most
// continue_max_scans scans in a row: the scans where Eq. 3 marks none of a walker's cells
// (cells hit again while it turns or stands, cells uncovered in its own shadow). The
// predicted position is the previous centroid plus, when predict_velocity, the object's
// per-scan displacement (constant velocity; the mean of its last steps, at most
// max_step_m). The gate (hysteresis above) uses the same prediction. A continued object
// whose centroid lies within the gates of an object already reported is dropped (one
// object per walker). Weak evidence (continuation; the gate when gate_needs_step) only
// continues an object whose displacement is at least continue_min_step_m per scan: a ghost
// on structure stands still (a walker that stops is static by Eq. 3 anyway). Objects after
// the Eq. 3 ones (ids continue) are the continued ones, MovingObject::coasted > 0.
// Line-of-sight shape test (Detect(grid, laser) only, max_depth_m > 0): a cluster spread
// along the line of sight (deeper than max_depth_m and depth_ratio times its width) is a
// surface seen at grazing incidence and is dropped with its cells.
// Support (min_support_cells): an object of fewer moving cells is reported only when that
// many non-static hit cells of the scan lie near it; otherwise it is remembered unreported.
// Lost objects (lost_max_scans): a moving object nothing takes up is remembered, unreported,
// on its prediction (gates growing by lost_gate_growth_m per scan) so that the gate or the
// continuation can take it up when it is seen again (docs/notes/grid_turns.md).
// Grazing incidence (Detect(grid, scan) only, max_incidence_deg > 0): a hit whose beam meets
// the local surface (the line through the neighbouring returns of the same surface, both
// sides) more than max_incidence_deg from its normal is a grazing hit; a cell of the latest
// scan whose every hit is grazing is no candidate for Eq. 3, for the continuation or for
// support. Along a wall seen at grazing incidence the returns lie centimetres apart in range
// but decimetres apart along the wall, so a small pose error puts them in cells that earlier
// beams, passing just beside the wall, saw free: moving cells that travel with the robot
// (csail.log, docs/GRID.md). A person's leg faces the beam (only its edges graze).
// Blobs (Detect(grid, scan) only, blob_min_cells > 0): small clusters on a few returns that
// stand out of the scan, far from the laser, seen in two scans in a row (see the option);
// receding blobs (recede_max_m > 0): a far blob's returns are moving cells when its beams
// cross free the cells it stood in a moment ago (a walker receding in its own shadow).
// The SPEC §3 rules without any of this: track_gate_m = 0, continue_gate_m = 0,
// max_depth_m = 0, min_support_cells = 0, lost_max_scans = 0, max_incidence_deg = 0,
// blob_min_cells = 0.
//
// Thread safety: Detect reuses scratch buffers, so one detector per thread.
#pragma once

#include <cstdint>
#include <vector>

#include "common/laser_scan.h"
#include "detect/grid/moving_object.h"
#include "detect/grid/occupancy_grid.h"

namespace lookout::grid {

enum class CandidateCells { kHitOnly, kAllObserved };
enum class StaticNeighbourRule { kConfident, kPersistent, kEither };

struct MovingObjectOptions {
  int ratio_n = 2;  // N of Eq. 3
  CandidateCells candidates = CandidateCells::kHitOnly;
  int static_neighbour_radius = 2;  // cells; 0 disables the filter (2: measured, docs/GRID.md)
  // A neighbour is "static occupied" when OG > 0.5, it is not Eq. 3-moving and its OG is
  // at least this. 0.5 is SPEC §3 read literally; higher values (confidently occupied)
  // stop a walker's own cells from the previous scans from vetoing its moving cells.
  double static_min_probability = 0.9;
  // ... and it was observed free in at most this many of the last J scans. 0 keeps a
  // walker's own recent cells (free before it came) from counting as static structure.
  // Negative: no limit (SPEC §3 read literally).
  int static_max_free = -1;
  StaticNeighbourRule static_rule = StaticNeighbourRule::kEither;
  // kPersistent / kEither: a neighbour is static when observed occupied in at least this many of
  // the last J scans (1..J; measured, docs/GRID.md).
  int static_min_occupied = 4;
  double cluster_distance_m = 0.25;
  int min_cells = 3;
  // Hysteresis (see above); 0 disables it (SPEC §3 read literally). 0.3 m: measured.
  double track_gate_m = 0.3;
  int track_min_cells = 1;
  // Track-before-detect continuation (see above); 0 disables it (measured, docs/notes/grid_recall.md).
  double continue_gate_m = 0.3;
  int continue_max_scans = 8;  // consecutive continued scans before an object is dropped (>= 1)
  // Continued cells must have been observed free in at least this many of the last J scans
  // (0: any; > 0 keeps only cells something moved into).
  int continue_min_free = 0;
  // Only objects whose (smoothed) displacement per scan is at least this are continued (0: any;
  // 0.01 m at 40 Hz = 0.4 m/s).
  double continue_min_step_m = 0.01;
  // The step rule applies once an object has been associated over this many scans (0: at
  // once; its velocity is 0 until its first association).
  int still_min_age = 0;
  // The hysteresis gate, too, keeps only objects moving by continue_min_step_m per scan.
  bool gate_needs_step = true;
  // Clusters kept by the hysteresis gate count towards continue_max_scans like continued
  // objects (only a cluster of min_cells resets the count); with continuation on only.
  bool gate_counts_as_continued = false;
  bool predict_velocity = true;  // constant-velocity prediction for the gates
  double max_step_m = 0.1;       // largest predicted displacement per scan, m (> 0)
  // Line-of-sight shape test (needs the laser position, Detect(grid, laser)): a cluster whose
  // cells span more than max_depth_m along the line of sight from the laser, and more than
  // depth_ratio times their extent across it, is a surface seen at grazing incidence, not a
  // person (one scan hits a person within ~0.35 m in depth: two legs 0.2 m apart). 0: off.
  double max_depth_m = 0.3;
  double depth_ratio = 3.0;
  // Lost objects: a moving object of the previous scan that nothing continues is kept,
  // unreported, on its constant-velocity prediction for up to this many scans, so that the
  // gate and the continuation can take it up again when it reappears (it left the field of
  // view or was occluded). 0: forgotten at once.
  int lost_max_scans = 40;
  double lost_gate_growth_m = 0.02;  // the gates of a lost object grow by this per scan lost, m
  // Support (see the .cc): an object of fewer moving cells than this is reported only when
  // this many non-static hit cells of the latest scan lie within cluster_distance_m of it.
  // 0 or 1: off.
  int min_support_cells = 3;
  // Split: a cluster holding the predictions of two or more moving objects of the previous
  // scan that were at least this far apart (two walkers passing within cluster_distance_m)
  // is divided between them, each cell to the nearest prediction. 0: off.
  double split_min_separation_m = 0.3;  // measured (docs/GRID.md); a walker's legs are 0.2 m apart
  // Grazing incidence (see above; Detect(grid, scan) only): degrees from the surface normal
  // beyond which a hit is grazing, 0: off. The surface at a hit is fitted to up to
  // incidence_window returns on each side; consecutive returns belong to one surface when
  // they lie at most incidence_link times the beam spacing at their range apart (a wall at
  // incidence a spaces its returns by range * increment / cos(a): 8 = cos(82.8 deg)).
  double max_incidence_deg = 0.0;
  int incidence_window = 2;
  double incidence_link = 8.0;
  // Blobs (Detect(grid, scan) only, blob_min_cells > 0): a cluster under min_cells that the
  // gate does not keep is still reported when it has at least blob_min_cells cells, lies at
  // least blob_min_range_m from the laser, and every one of its cells holds a return of a
  // blob of the latest scan and has no static occupied cell (the filter's rule) within
  // blob_static_radius_m. A blob is a run of returns, each within blob_link_m of the next,
  // at most blob_max_width_m from end to end, standing out at least blob_min_jump_m in front
  // of the returns beside it (a beam without a return stands out for it; the scan's first
  // and last beams end no blob). Why: a far walker's legs are hit by a few beams that fall
  // in one or two cells, under min_cells (crowded scenario, docs/GRID.md); a wall, or the
  // end of one, is no blob. Nearer than blob_min_range_m a walker is hit by enough beams
  // for min_cells moving cells (a 0.12 m leg at 4 m spans 7 beams of 0.25 deg), and the
  // small clusters there were clutter (csail.log); the static radius keeps out the flicker
  // of thin structure (the leg logs). 0.03 m counts a 3 cm cell's four neighbours; 0.06 m
  // (session 15) also counted the diagonal ones and the next ring, and crowded seeds 6 and 8
  // fell under 0.95 recall with it, while the leg logs, csail.log and robotdata1.log read
  // the same at 0.03 (docs/GRID.md, session 16). 0: off.
  int blob_min_cells = 1;
  // 3 m since session 18 (4 before): on a 1-degree laser (the CMU logs) a leg at 3-4 m is 1-2
  // returns, under min_cells at 3 cm, and the walkers added to those logs gained 0.01-0.03
  // recall at the same precision; csail.log 0.198 -> 0.207, the simulated scenarios and the
  // leg logs' recall and precision the same (docs/GRID.md, "Walkers added to real logs").
  double blob_min_range_m = 3.0;
  double blob_static_radius_m = 0.03;
  double blob_link_m = 0.2;       // joins a walker's two legs (0.2 m apart) at range
  double blob_max_width_m = 0.4;  // two legs side by side
  double blob_min_jump_m = 0.3;
  // ... and only once such a cluster has been seen in this many scans in a row, each within
  // track_gate_m of the one before (1: at once): a walker stays a blob, noise blinks.
  int blob_confirm_scans = 2;
  // Receding blobs (with blobs on, recede_max_m > 0): the return of a blob whose beam, this
  // scan, crossed free a cell between recede_min_m and recede_max_m in front of it that was
  // hit in the last J scans is a moving cell though Eq. 3 does not mark it: a walker
  // receding along the line of sight, whose new cells lay in its own shadow (never seen
  // free), leaves the cells it stood in free behind it. 0: off.
  double recede_max_m = 0.3;
  double recede_min_m = 0.06;
  // ... only on scans whose laser moved at most recede_max_step_m and turned at most
  // recede_max_turn_rad since the previous scan: the test compares this scan's free
  // crossings with the hits of earlier scans, and after a larger step a pose error of a few
  // centimetres puts a surface's earlier hits in front of its new returns.
  // And only for returns at least recede_min_range_m away: nearer (from 4 m), on the leg
  // logs, receding returns made objects near no labelled leg at the edge of the labelled
  // box (docs/GRID.md, session 15); the far walkers it is for lie beyond 6 m.
  double recede_min_range_m = 6.0;
  double recede_max_step_m = 0.05;
  double recede_max_turn_rad = 0.05;

  // Throws std::invalid_argument naming the field and value that are wrong.
  void Validate() const;
};

struct MovingDetection {
  std::vector<CellIndex> moving_cells;  // after the static-neighbour filter
  std::vector<MovingObject> objects;    // sorted by id (Eq. 3 objects, then continued ones)
  int candidates = 0;
  int eq3_moving = 0;           // candidates passing Eq. 3
  int relabelled_static = 0;    // removed by the static-neighbour filter
  int dropped_small = 0;        // clusters under min_cells (and not kept by the gate)
  int kept_by_gate = 0;         // clusters under min_cells kept by the hysteresis gate
  int continued = 0;            // objects continued from hit, non-static cells (no Eq. 3 cluster)
  int rejected_grazing = 0;     // clusters rejected by the line-of-sight shape test
  int lost = 0;                 // objects kept unreported (lost_max_scans)
  int unsupported = 0;          // objects not reported for want of support (min_support_cells)
  int split = 0;                // clusters divided between previous objects (split_min_separation_m)
  int grazing_cells = 0;        // hit cells of the scan left out as grazing (max_incidence_deg)
  int receding = 0;             // moving cells added as returns of receding blobs (recede_max_m)
  int kept_as_blob = 0;         // clusters under min_cells kept as blobs of the scan (blob_min_cells)
};

class MovingObjectDetector {
 public:
  explicit MovingObjectDetector(const MovingObjectOptions& options);

  // Detect keeps the previous call's objects for the hysteresis gate: call it once per scan,
  // in order (Reset() forgets them).
  // Requires grid.options().collect_observed_occupied when candidates == kAllObserved
  // (throws std::invalid_argument otherwise).
  // Detect(grid) skips the line-of-sight shape test (max_depth_m), which needs the laser
  // position of the latest scan (global frame): Detect(grid, laser).
  MovingDetection Detect(const OccupancyGrid& grid) { return DetectImpl(grid, nullptr, nullptr); }
  MovingDetection Detect(const OccupancyGrid& grid, const Eigen::Vector2d& laser) {
    return DetectImpl(grid, &laser, nullptr);
  }
  // The same with the latest scan (the one just inserted into the grid, with the pose it
  // was inserted at): the laser position is its laser_pose and, when max_incidence_deg > 0,
  // its grazing hits are no candidates (see above).
  MovingDetection Detect(const OccupancyGrid& grid, const LaserScan& scan) {
    const Eigen::Vector2d laser(scan.laser_pose.x, scan.laser_pose.y);
    return DetectImpl(grid, &laser, &scan);
  }

  // Per beam of `scan`: 1 when it is a hit at grazing incidence (above), else 0.
  static std::vector<char> GrazingBeams(const LaserScan& scan, double max_incidence_deg, int window, double link);

  // Per beam of `scan`: 1 when it is a return of a blob (blob_min_cells above), else 0.
  static std::vector<char> BlobBeams(const LaserScan& scan, double link_m, double max_width_m, double min_jump_m);

  // Eq. 3 for one cell of the grid as of its latest scan.
  static bool IsMoving(const OccupancyGrid& grid, CellIndex c, int ratio_n);

  void Reset() {
    previous_.clear();
    blob_chains_.clear();
    has_last_laser_ = false;
  }

  const MovingObjectOptions& options() const { return options_; }

 private:
  MovingDetection DetectImpl(const OccupancyGrid& grid, const Eigen::Vector2d* laser, const LaserScan* scan);
  // Per cell of grid.HitCells(): 1 when every hit of `scan` in it is grazing.
  void MarkGrazingCells(const OccupancyGrid& grid, const LaserScan& scan);
  // How many scans in a row (this one included) a blob cluster at `centroid` has been seen,
  // within sqrt(gate2) of the last; appends it to `next` (blob_confirm_scans).
  int ChainBlob(const Eigen::Vector2d& centroid, double gate2, std::vector<std::pair<Eigen::Vector2d, int>>* next) const;
  // Sorted cells of the latest scan that hold a return of a blob (BlobBeams).
  void MarkBlobCells(const OccupancyGrid& grid, const LaserScan& scan);
  std::vector<char> grazing_hit_;
  std::vector<int64_t> blob_cells_;
  // Clusters of the previous scan that passed the blob tests, and how many scans in a row.
  std::vector<std::pair<Eigen::Vector2d, int>> blob_chains_;
  std::vector<CellIndex> receding_cells_;  // return cells of receding blobs (recede_max_m)
  Pose2D last_laser_;  // the previous scan's laser pose (Detect(grid, scan))
  bool has_last_laser_ = false;
  MovingObjectOptions options_;
  std::vector<int> order_, parent_;
  std::vector<CellIndex> candidates_;
  // An object reported for the previous scan: where it was, its per-scan displacement and
  // how many scans in a row it has been continued without an Eq. 3 cluster.
  struct Previous {
    Eigen::Vector2d centroid{0, 0};
    Eigen::Vector2d velocity{0, 0};
    int coasted = 0;
    int age = 0;  // scans it has been associated with an object of the scan before
    int lost = 0;  // scans it has not been seen (lost_max_scans); centroid is then predicted
    Eigen::Vector2d observed{0, 0};  // where it was last seen
  };
  bool StillObject(const Previous& q) const;
  std::vector<Previous> previous_;
  std::vector<char> used_;
};

}  // namespace lookout::grid
