// Laser segments and their shape features (Arras, Mozos and Burgard, ICRA 2007, and the
// leg_tracker package's cluster features): a scan is cut into segments of consecutive
// returns wherever two successive returns lie farther apart than jump_distance_m; each
// segment of at least min_points returns gets a fixed vector of features that a boosted
// classifier (leg_classifier.h) turns into a person-likeness (leg) score.
//
// Features, in the order of LegFeature (laser frame, metres and radians):
//   points                number of returns n
//   std_dev               sqrt(mean |p - centroid|^2)
//   median_dev            mean |p - median| (median per coordinate)
//   jump_prev, jump_next  distance from the first (last) return to the last (first) return
//                         of the neighbouring segment in beam order, of any size; kMaxJump
//                         when there is none
//   width                 |p_last - p_first|
//   linearity             sum of squared distances to the total-least-squares line
//   circularity           sum of squared radial residuals of the algebraic circle fit (Kasa)
//   radius                that circle's radius, at most kMaxRadius (collinear points:
//                         kMaxRadius, circularity = linearity)
//   boundary_length       sum |p_i - p_{i-1}|
//   boundary_regularity   standard deviation of those distances
//   mean_curvature        mean over interior returns of 4 A / (a b c), the triangle of
//                         p_{i-1}, p_i, p_{i+1} (the inverse radius through the three)
//   mean_angle_difference mean over interior returns of the angle between p_i - p_{i-1} and
//                         p_{i+1} - p_i
//   iav_mean, iav_std     the inscribed angle at interior returns between p_first - p_i and
//                         p_last - p_i (constant on a circular arc, pi on a line): mean, std
//   range                 distance from the laser to the centroid
// With fewer than 3 returns the shape features that need three points are 0.
//
// Thread safety: plain functions of their arguments.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string_view>
#include <vector>

#include "common/laser_scan.h"

namespace lookout::grid {

enum LegFeature : int {
  kPoints,
  kStdDev,
  kMedianDev,
  kJumpPrev,
  kJumpNext,
  kWidth,
  kLinearity,
  kCircularity,
  kRadius,
  kBoundaryLength,
  kBoundaryRegularity,
  kMeanCurvature,
  kMeanAngleDifference,
  kIavMean,
  kIavStd,
  kRange,
  kLegFeatureCount
};

// The names above, in order (the model file lists them; a file with other names is refused).
extern const std::array<std::string_view, kLegFeatureCount> kLegFeatureNames;

inline constexpr double kMaxJump = 10.0;    // m: jump to a neighbour that does not exist
inline constexpr double kMaxRadius = 10.0;  // m: largest circle radius reported

using LegFeatures = std::array<float, kLegFeatureCount>;

struct LegSegmentOptions {
  double jump_distance_m = 0.13;  // leg_tracker's cluster_dist_euclid
  int min_points = 3;             // leg_tracker's min_points_per_cluster
  // Segments whose centroid lies farther from the laser are skipped (0: no limit).
  double max_range_m = 0.0;

  void Validate() const;  // throws std::invalid_argument naming the field and value
};

struct LaserSegment {
  int first_beam = 0, last_beam = 0;         // inclusive beam indices of its first/last return
  std::vector<Eigen::Vector2d> points;       // laser frame, in beam order
  Eigen::Vector2d centroid_laser{0, 0};      // laser frame
  Eigen::Vector2d centroid{0, 0};            // global frame (scan.laser_pose)
  LegFeatures features{};
};

// The segments of at least min_points returns (and within max_range_m), in beam order,
// with their features.
std::vector<LaserSegment> SegmentScan(const LaserScan& scan, const LegSegmentOptions& options);

// The features of one segment's returns (laser frame, beam order) with the given jump
// distances to its neighbours. Requires at least one point.
LegFeatures ComputeLegFeatures(const std::vector<Eigen::Vector2d>& points, double jump_prev,
                               double jump_next);

}  // namespace lookout::grid
