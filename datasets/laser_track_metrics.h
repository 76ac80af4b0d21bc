// Scores per-scan moving objects against ground-truth positions.
//
// Per scored scan, detections and truths are matched one to one, greedily by increasing
// distance, when closer than match_radius_m: matches are true positives (their distance
// is a position error), unmatched detections false positives, unmatched truths false
// negatives. With an ROI (global frame) or a max range (from the laser), detections and
// truths outside are ignored. precision = tp / (tp + fp), recall = tp / (tp + fn), f1 their
// harmonic mean; each is NaN when its denominator is 0. With group_truths_m, a scan's truths
// are first joined into groups (single linkage: closer than that to one of the group) and
// each group is one truth at its mean: labelled legs scored as people, so that a person
// reported as two leg objects is one true positive and one false positive. The ROI and the
// range apply to the group's mean.
//
// Ignored truths (AddScan's `ignored`, e.g. people slower than `track --gt-min-speed`) are
// matched like the others, but a match with one counts nothing: no true positive, no false
// positive, and an ignored truth left unmatched is no miss. So an object on a standing
// person is not held against the tracker, and does not help it either. A group of truths
// is ignored only when all of its members are. Not thread-safe (accumulates).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace lookout::datasets {

struct TrackScoreOptions {
  double match_radius_m = 0.5;
  std::optional<Eigen::Vector4d> roi;  // x0, y0, x1, y1 (global frame), x0 < x1, y0 < y1
  double max_range_m = 0.0;            // 0: no limit
  double group_truths_m = 0.0;         // > 0: truths this close are one (legs into people); 0: off

  void Validate() const;  // throws std::invalid_argument naming the field
};

struct TrackScore {
  int64_t scored_scans = 0;
  int64_t true_positives = 0, false_positives = 0, false_negatives = 0;
  int64_t ignored_truths = 0;      // ignored truths (after grouping) inside the ROI and range
  int64_t ignored_detections = 0;  // detections matched with one of them
  double precision = 0, recall = 0, f1 = 0;
  double median_position_error_m = 0;  // NaN without matches
  double mean_position_error_m = 0;
};

class TrackScorer {
 public:
  explicit TrackScorer(const TrackScoreOptions& options);

  // One scored scan. Returns the number of true positives in it. `ignored` is empty (every
  // truth counts) or holds one flag per truth (non-zero: ignored, above).
  int AddScan(const Eigen::Vector2d& laser_position, const std::vector<Eigen::Vector2d>& truths,
              const std::vector<Eigen::Vector2d>& detections, const std::vector<char>& ignored = {});
  TrackScore Result() const;

 private:
  bool Inside(const Eigen::Vector2d& laser, const Eigen::Vector2d& p) const;

  TrackScoreOptions options_;
  TrackScore score_;
  std::vector<double> errors_;
};

}  // namespace lookout::datasets
