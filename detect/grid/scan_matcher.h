// Pose correction before the grid update (issue 19): a real-time correlative scan matcher
// in the manner of Cartographer's RealTimeCorrelativeScanMatcher, followed by a Gauss-
// Newton refinement on the interpolated map (as Hector SLAM / Cartographer's Ceres
// matcher), written on Eigen.
//
// The matcher keeps its own map: a dense likelihood field over the grid's rectangle at
// `resolution_m` (one byte a cell: 255 * exp(-d^2 / 2 sigma^2) to the nearest hit inserted so
// far, kept as the maximum over the hits' kernels). Each scan's odometry laser pose, moved
// by the current correction (map <- odometry), seeds the search; the best of the
// candidates within +-linear_window_m and +-angular_window_deg (all angles, all integer
// cell offsets: exhaustive, one rotation of the points per angle) is refined by Gauss-
// Newton on the bilinear field, and the result, when good enough (mean likelihood >=
// min_score over >= min_points points), updates the correction and is inserted into the
// map; a scan of new ground (a lower score) goes into the map at its prediction, the
// correction unchanged, so that the map grows with the robot. The corrected laser pose and robot pose are the odometry poses moved by the
// correction, so the robot pose follows the laser's.
//
// Motion filter: a scan is matched only when odometry moved by min_translation_m or
// min_rotation_deg since the last matched scan (Cartographer's motion filter): a static
// sensor is never matched and its poses stay exactly the odometry's (identity correction).
//
// Thread safety: one thread; Correct() mutates the map.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "common/laser_scan.h"
#include "common/pose2d.h"
#include "detect/grid/occupancy_grid.h"

namespace lookout::grid {

struct ScanMatcherOptions {
  // Likelihood field cell: 5 cm keeps the map of the paper's 60 x 80 m in 1.9 MB (fits
  // the cache next to the grid) while the refinement gives sub-cell poses.
  double resolution_m = 0.05;
  // Kernel of a hit in the field (std, m): wide enough that one search cell off still sees
  // the wall (the refinement's basin), narrow enough to keep corners apart.
  double sigma_m = 0.05;
  // Search window around the odometry seed. The correction is carried from scan to scan,
  // so only the drift since the last matched scan is searched: at 40 Hz that is millimetres;
  // the window is for odometry jumps (a slip, a bump).
  double linear_window_m = 0.15;
  double angular_window_deg = 2.0;
  // 0.25 deg moves a point at 10 m by 4.4 cm, under a field cell: the refinement finishes.
  double angular_step_deg = 0.25;
  // Gauss-Newton iterations after the search (0: the search's cell-sized result).
  int refine_iterations = 8;
  // Points: hits within [min_range_m, max_range_m], thinned along the scan to one per
  // point_spacing_m (near walls carry hundreds of beams that say the same).
  double min_range_m = 0.1;
  double max_range_m = 20.0;
  double point_spacing_m = 0.05;
  // A match counts when at least min_points points reach a mean likelihood of min_score
  // (0..1) at the refined pose; otherwise the scan keeps the prediction.
  int min_points = 30;
  double min_score = 0.4;
  // Motion filter (see above).
  double min_translation_m = 0.005;
  double min_rotation_deg = 0.25;
  // Constant velocity of the motion odometry did not explain: the seed of each search is
  // moved on by the correction's change between the last two matched scans (in the laser
  // frame, per scan the motion filter let through since). For logs without odometry
  // (every pose the origin), where the whole motion is "unexplained" and the search window
  // would otherwise have to hold a scan's whole turn; off by default, since with odometry
  // the correction is drift.
  bool predict_unexplained_motion = false;
  // Cost of leaving the seed, Cartographer's translation / rotation delta cost: the score
  // of a candidate is multiplied by exp(-(w_t |dt|^2 + w_r dtheta^2)) (dt in m, dtheta in rad);
  // breaks ties towards odometry in long corridors.
  double translation_cost = 10.0;
  double rotation_cost = 10.0;

  // Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

struct ScanMatchResult {
  Pose2D laser_pose;     // corrected (map frame)
  Pose2D robot_pose;     // corrected (map frame)
  bool matched = false;  // this scan updated the correction
  bool moved = false;    // the motion filter let it through
  int points = 0;        // points of the scan, when moved (0 otherwise)
  double score = 0;      // mean likelihood at the refined pose, 0..1 (0 when not searched)
};

class ScanMatcher {
 public:
  // The field covers the grid's rectangle (origin, width, height of `extent`).
  ScanMatcher(const ScanMatcherOptions& options, const OccupancyGridOptions& extent);

  // Corrects one scan (its laser_pose / robot_pose are odometry) and inserts it into the
  // map when matched (the first scan is inserted at its odometry pose).
  ScanMatchResult Correct(const LaserScan& scan);

  // map <- odometry: corrected = correction() ∘ odometry.
  const Pose2D& correction() const { return correction_; }
  const ScanMatcherOptions& options() const { return options_; }
  // Likelihood field value (0..255) of the cell containing a map point (0 outside).
  int FieldAt(const Eigen::Vector2d& p) const;

 private:
  void CollectPoints(const LaserScan& scan);
  void Insert(const Pose2D& laser);
  // Mean likelihood (0..1) of the points at `pose`, bilinear; gradient wrt x, y, theta.
  double Evaluate(const Pose2D& pose, Eigen::Vector3d* gradient, Eigen::Matrix3d* hessian) const;
  Pose2D Search(const Pose2D& seed) const;
  Pose2D Refine(const Pose2D& start) const;

  ScanMatcherOptions options_;
  double origin_x_ = 0, origin_y_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<uint8_t> field_;
  std::vector<uint8_t> kernel_;  // (2k+1)^2 values
  int kernel_radius_ = 0;
  std::vector<Eigen::Vector2d> points_;  // laser frame, this scan
  Pose2D correction_;
  Pose2D last_matched_odom_;
  bool started_ = false;
  // predict_unexplained_motion: the last matched scan's unexplained motion (corrected pose
  // against the prediction without it, laser frame) over the scans it took; scans_ counts
  // the scans the motion filter let through.
  Pose2D unexplained_;
  bool has_unexplained_ = false;
  long scans_ = 0, last_match_scan_ = 0, match_gap_ = 1;
};

}  // namespace lookout::grid
