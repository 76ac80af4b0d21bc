#include "train/leg_trainer.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "train/stage_booster.h"

namespace lookout::train {

void LegTrainOptions::Validate() const {
  segments.Validate();
  const auto bad = [](const char* field, double v, const char* want) {
    std::ostringstream s;
    s << "LegTrainOptions." << field << " = " << v << ": " << want;
    throw std::invalid_argument(s.str());
  };
  if (!(label_radius_m > 0) || !std::isfinite(label_radius_m)) bad("label_radius_m", label_radius_m, "must be > 0");
  if (!(box_margin_m >= 0) || !std::isfinite(box_margin_m)) bad("box_margin_m", box_margin_m, "must be >= 0");
  if (rounds < 1 || rounds > 10000) bad("rounds", rounds, "must lie in [1, 10000]");
}

void LegSamples::Append(const LegSamples& o) {
  positives.insert(positives.end(), o.positives.begin(), o.positives.end());
  negatives.insert(negatives.end(), o.negatives.begin(), o.negatives.end());
  ignored += o.ignored;
  scans += o.scans;
  labels += o.labels;
  labels_matched += o.labels_matched;
}

LegSamples LabelledLogSamples(const datasets::LaserLog& log, const datasets::GroundTruth& truth,
                              const LegTrainOptions& options) {
  options.Validate();
  LegSamples out;
  // The marked box: the labels' bounding box (their frame), grown by the margin.
  Eigen::Vector2d lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& [scan, points] : truth.by_scan)
    for (const auto& p : points) lo = lo.cwiseMin(p.position), hi = hi.cwiseMax(p.position);
  lo.array() -= options.box_margin_m;
  hi.array() += options.box_margin_m;
  const bool laser_frame = truth.frame == datasets::GroundTruthFrame::kLaser;
  const double r2 = options.label_radius_m * options.label_radius_m;
  for (size_t k = 0; k < log.scans.size(); ++k) {
    ++out.scans;
    const auto segs = grid::SegmentScan(log.scans[k], options.segments);
    const auto it = truth.by_scan.find(static_cast<int64_t>(k));
    static const std::vector<datasets::GroundTruthPoint> kNone;
    const auto& labels = it != truth.by_scan.end() ? it->second : kNone;
    out.labels += static_cast<int64_t>(labels.size());
    std::vector<char> matched(labels.size(), 0);
    for (const auto& s : segs) {
      const Eigen::Vector2d c = laser_frame ? s.centroid_laser : s.centroid;
      bool positive = false;
      for (size_t i = 0; i < labels.size(); ++i)
        if ((labels[i].position - c).squaredNorm() <= r2) positive = true, matched[i] = 1;
      if (positive) {
        out.positives.push_back(s.features);
      } else if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) {
        ++out.ignored;
      } else {
        out.negatives.push_back(s.features);
      }
    }
    for (char m : matched) out.labels_matched += m;
  }
  return out;
}

LegSamples NegativeLogSamples(const datasets::LaserLog& log, const LegTrainOptions& options) {
  options.Validate();
  LegSamples out;
  for (const auto& scan : log.scans) {
    ++out.scans;
    for (const auto& s : grid::SegmentScan(scan, options.segments)) out.negatives.push_back(s.features);
  }
  return out;
}

grid::LegModel TrainLegModel(const LegSamples& samples, const LegTrainOptions& options) {
  options.Validate();
  if (samples.positives.empty() || samples.negatives.empty())
    throw std::invalid_argument("TrainLegModel: needs positive and negative segments (" +
                                std::to_string(samples.positives.size()) + " positives, " +
                                std::to_string(samples.negatives.size()) + " negatives)");
  std::vector<const float*> rows;
  rows.reserve(samples.positives.size() + samples.negatives.size());
  for (const auto& f : samples.positives) rows.push_back(f.data());
  for (const auto& f : samples.negatives) rows.push_back(f.data());
  StageBooster booster(rows, static_cast<int>(samples.positives.size()), grid::kLegFeatureCount, 0.5);
  for (int i = 0; i < options.rounds; ++i) booster.AddWeak();
  grid::LegModel m;
  m.segments = options.segments;
  m.segments.max_range_m = 0;
  for (const auto& s : booster.stumps()) m.stumps.push_back({s.feature, s.threshold, s.v1, s.v2});
  m.decision_threshold = 0.f;
  return m;
}

LegEvaluation EvaluateLegModel(const grid::LegModel& model, const LegSamples& samples) {
  LegEvaluation e;
  for (const auto& f : samples.positives) (model.LegLike(f) ? e.true_positives : e.false_negatives)++;
  for (const auto& f : samples.negatives) (model.LegLike(f) ? e.false_positives : e.true_negatives)++;
  const double p = static_cast<double>(e.true_positives + e.false_negatives);
  const double n = static_cast<double>(e.true_negatives + e.false_positives);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  e.accuracy = p + n > 0 ? (e.true_positives + e.true_negatives) / (p + n) : nan;
  e.hit_rate = p > 0 ? e.true_positives / p : nan;
  e.false_alarm = n > 0 ? e.false_positives / n : nan;
  e.balanced_accuracy = 0.5 * (e.hit_rate + 1 - e.false_alarm);
  return e;
}

std::vector<LegHoldOut> LeaveOneLogOut(const std::vector<LegSamples>& labelled, const LegSamples& negatives,
                                       const LegTrainOptions& options) {
  std::vector<LegHoldOut> out;
  for (size_t i = 0; i < labelled.size(); ++i) {
    LegSamples train = negatives;
    for (size_t j = 0; j < labelled.size(); ++j)
      if (j != i) train.Append(labelled[j]);
    LegHoldOut h;
    h.model = TrainLegModel(train, options);
    h.evaluation = EvaluateLegModel(h.model, labelled[i]);
    out.push_back(std::move(h));
  }
  return out;
}

std::string LegEvaluation::Summary() const {
  char s[256];
  std::snprintf(s, sizeof s,
                "accuracy %.4f, hit rate %.4f (%lld of %lld legs), false alarm %.4f (%lld of %lld), "
                "balanced %.4f",
                accuracy, hit_rate, static_cast<long long>(true_positives),
                static_cast<long long>(true_positives + false_negatives), false_alarm,
                static_cast<long long>(false_positives), static_cast<long long>(false_positives + true_negatives),
                balanced_accuracy);
  return s;
}

}  // namespace lookout::train
