#include "datasets/laser_track_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

#include "common/disjoint_sets.h"

namespace lookout::datasets {

void TrackScoreOptions::Validate() const {
  if (!(match_radius_m > 0) || !std::isfinite(match_radius_m))
    throw std::invalid_argument("TrackScoreOptions.match_radius_m = " + std::to_string(match_radius_m) +
                                ": must be > 0");
  if (!(max_range_m >= 0)) throw std::invalid_argument("TrackScoreOptions.max_range_m must be >= 0");
  if (!(group_truths_m >= 0) || !std::isfinite(group_truths_m))
    throw std::invalid_argument("TrackScoreOptions.group_truths_m = " + std::to_string(group_truths_m) +
                                ": must be >= 0 (0: off)");
  if (roi && !((*roi)[0] < (*roi)[2] && (*roi)[1] < (*roi)[3]))
    throw std::invalid_argument("TrackScoreOptions.roi: need x0 < x1 and y0 < y1");
}

TrackScorer::TrackScorer(const TrackScoreOptions& options) : options_(options) { options_.Validate(); }

bool TrackScorer::Inside(const Eigen::Vector2d& laser, const Eigen::Vector2d& p) const {
  if (options_.roi) {
    const auto& r = *options_.roi;
    if (p.x() < r[0] || p.x() > r[2] || p.y() < r[1] || p.y() > r[3]) return false;
  }
  return options_.max_range_m <= 0 || (p - laser).norm() <= options_.max_range_m;
}

namespace {

// Single-linkage groups of the points closer than `distance` (a scan's few labels: the
// quadratic pass is enough), each as its mean; a group is ignored when all its points are.
void GroupMeans(std::vector<Eigen::Vector2d>* points, std::vector<char>* ignored, double distance) {
  const int n = static_cast<int>(points->size());
  const std::vector<int> group =
      SingleLinkageRoots(n, [&](int i, int j) { return ((*points)[i] - (*points)[j]).norm() < distance; });
  std::vector<Eigen::Vector2d> sum(n, Eigen::Vector2d::Zero());
  std::vector<int> count(n, 0);
  std::vector<char> all_ignored(n, 1);
  for (int i = 0; i < n; ++i) {
    const int r = group[i];
    sum[r] += (*points)[i];
    ++count[r];
    if (!(*ignored)[i]) all_ignored[r] = 0;
  }
  std::vector<Eigen::Vector2d> means;
  std::vector<char> flags;
  for (int i = 0; i < n; ++i)
    if (count[i]) means.push_back(sum[i] / count[i]), flags.push_back(all_ignored[i]);
  *points = std::move(means);
  *ignored = std::move(flags);
}

}  // namespace

int TrackScorer::AddScan(const Eigen::Vector2d& laser, const std::vector<Eigen::Vector2d>& truths_given,
                         const std::vector<Eigen::Vector2d>& detections_in, const std::vector<char>& ignored_given) {
  if (!ignored_given.empty() && ignored_given.size() != truths_given.size())
    throw std::invalid_argument("TrackScorer::AddScan: " + std::to_string(ignored_given.size()) + " ignored flags for " +
                                std::to_string(truths_given.size()) + " truths");
  std::vector<Eigen::Vector2d> truths_in = truths_given;
  std::vector<char> ignored_in = ignored_given.empty() ? std::vector<char>(truths_given.size(), 0) : ignored_given;
  for (char& f : ignored_in) f = f != 0;
  if (options_.group_truths_m > 0) GroupMeans(&truths_in, &ignored_in, options_.group_truths_m);
  std::vector<Eigen::Vector2d> truths, dets;
  std::vector<char> ignored;
  for (size_t i = 0; i < truths_in.size(); ++i)
    if (Inside(laser, truths_in[i])) truths.push_back(truths_in[i]), ignored.push_back(ignored_in[i]);
  for (const auto& p : detections_in)
    if (Inside(laser, p)) dets.push_back(p);
  std::vector<std::tuple<double, int, int>> pairs;
  const double r = options_.match_radius_m;
  for (int i = 0; i < static_cast<int>(truths.size()); ++i)
    for (int j = 0; j < static_cast<int>(dets.size()); ++j) {
      const double d = (truths[i] - dets[j]).norm();
      if (d < r) pairs.emplace_back(d, i, j);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> used_t(truths.size(), 0), used_d(dets.size(), 0);
  int tp = 0, ignored_matches = 0;
  for (const auto& [d, i, j] : pairs) {
    if (used_t[i] || used_d[j]) continue;
    used_t[i] = used_d[j] = 1;
    if (ignored[i]) {
      ++ignored_matches;
      continue;
    }
    ++tp;
    errors_.push_back(d);
  }
  const auto n_ignored = static_cast<int64_t>(std::count(ignored.begin(), ignored.end(), 1));
  ++score_.scored_scans;
  score_.true_positives += tp;
  score_.ignored_truths += n_ignored;
  score_.ignored_detections += ignored_matches;
  score_.false_negatives += static_cast<int64_t>(truths.size()) - n_ignored - tp;
  score_.false_positives += static_cast<int64_t>(dets.size()) - tp - ignored_matches;
  return tp;
}

TrackScore TrackScorer::Result() const {
  TrackScore s = score_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double tp = static_cast<double>(s.true_positives);
  s.precision = s.true_positives + s.false_positives > 0 ? tp / (s.true_positives + s.false_positives) : nan;
  s.recall = s.true_positives + s.false_negatives > 0 ? tp / (s.true_positives + s.false_negatives) : nan;
  s.f1 = (s.precision + s.recall > 0) ? 2 * s.precision * s.recall / (s.precision + s.recall) : nan;
  if (errors_.empty()) {
    s.median_position_error_m = s.mean_position_error_m = nan;
  } else {
    std::vector<double> e = errors_;
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    double med = e[e.size() / 2];
    if (e.size() % 2 == 0) med = 0.5 * (med + *std::max_element(e.begin(), e.begin() + e.size() / 2));
    s.median_position_error_m = med;
    double sum = 0;
    for (double v : errors_) sum += v;
    s.mean_position_error_m = sum / errors_.size();
  }
  return s;
}

}  // namespace lookout::datasets
