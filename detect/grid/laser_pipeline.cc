#include "detect/grid/laser_pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lookout::grid {

void PersonLegOptions::Validate() const {
  const auto bad = [](const char* field, double v, const char* want) {
    std::ostringstream s;
    s << "PersonLegOptions." << field << " = " << v << ": " << want;
    throw std::invalid_argument(s.str());
  };
  if (!(reach_m >= 0) || !std::isfinite(reach_m)) bad("reach_m", reach_m, "must be >= 0");
  if (!(memory_s >= 0) || !std::isfinite(memory_s)) bad("memory_s", memory_s, "must be >= 0");
  if (!(same_object_m >= 0) || !std::isfinite(same_object_m)) bad("same_object_m", same_object_m, "must be >= 0");
  if (!(min_free_fraction >= 0 && min_free_fraction <= 1)) bad("min_free_fraction", min_free_fraction, "must lie in [0, 1]");
  if (!(max_range_m >= 0) || !std::isfinite(max_range_m)) bad("max_range_m", max_range_m, "must be >= 0");
  if (!(track_gate_m >= 0) || !std::isfinite(track_gate_m)) bad("track_gate_m", track_gate_m, "must be >= 0");
  if (!(track_max_s >= 0) || !std::isfinite(track_max_s)) bad("track_max_s", track_max_s, "must be >= 0");
  if (!(chain_score_offset <= 0) || !std::isfinite(chain_score_offset))
    bad("chain_score_offset", chain_score_offset, "must be <= 0");
  if (!(min_travel_m >= 0) || !std::isfinite(min_travel_m)) bad("min_travel_m", min_travel_m, "must be >= 0");
  if (!(structure_min_fraction >= 0 && structure_min_fraction <= 1))
    bad("structure_min_fraction", structure_min_fraction, "must lie in [0, 1]");
  if (!(structure_memory_s > 0) || !std::isfinite(structure_memory_s)) bad("structure_memory_s", structure_memory_s, "must be > 0");
  if (!(structure_bin_m > 0) || !std::isfinite(structure_bin_m)) bad("structure_bin_m", structure_bin_m, "must be > 0");
}

void LaserPipelineOptions::Validate() const {
  grid.Validate();
  objects.Validate();
  tracker.Validate();
  legs.Validate();
  self_filter.Validate();
  if (scan_matching) matcher.Validate();
  evidence.Validate();
}

LaserPipeline::LaserPipeline(const LaserPipelineOptions& options)
    : options_(options), grid_(options.grid), detector_(options.objects), tracker_(options.tracker) {
  options_.legs.Validate();
  options_.evidence.Validate();
  options_.self_filter.Validate();
  if (options_.scan_matching) matcher_.emplace(options_.matcher, options_.grid);
}

const MovingDetection& LaserPipeline::Process(const LaserScan& scan) {
  scan_ = scan;  // reuses the ranges' storage
  self_filtered_ = ApplySelfFilter(options_.self_filter, &scan_);  // before the matcher uses the body
  if (matcher_) {
    match_ = matcher_->Correct(scan_);
    scan_.laser_pose = match_.laser_pose;
    scan_.robot_pose = match_.robot_pose;
  }
  insert_stats_ = grid_.InsertScan(scan_);
  detection_ = detector_.Detect(grid_, scan_);
  const ObjectEvidenceOptions& e = options_.evidence;
  merged_ = MergeFragments(detection_.objects, e.merge_distance_m, e.merge_max_extent_m);
  if (options_.legs.model) ApplyLegs(scan_);
  const bool tracking = options_.track || e.require_track_motion;
  if (tracking) tracker_.Update(scan_.timestamp, Centroids());
  const double step = has_previous_ ? SensorStep(previous_laser_, scan_.laser_pose) : 0.0;
  previous_laser_ = scan_.laser_pose, has_previous_ = true;
  held_back_ = e.require_track_motion && step >= e.track_motion_min_step_m
                   ? KeepMovingTracks(detection_, tracker_.tracks(), options_.grid.resolution_m, grid_)
                   : 0;
  coasted_ = tracking ? ReportCoastingTracks(detection_, tracker_.tracks(), scan_, grid_, e, options_.tracker.accel_noise) : 0;
  return detection_;
}

void LaserPipeline::ApplyLegs(const LaserScan& scan) {
  const PersonLegOptions& o = options_.legs;
  const LegModel& model = *o.model;
  LegSegmentOptions so = model.segments;
  so.max_range_m = o.max_range_m;
  segments_ = SegmentScan(scan, so);
  segment_scores_.resize(segments_.size());
  for (size_t i = 0; i < segments_.size(); ++i) segment_scores_[i] = model.Score(segments_[i].features);
  // Long-lived structure: the fraction of recent scans (exponential memory of
  // structure_memory_s) that hit each structure_bin_m bin; updated with this scan's returns.
  const double t_now = scan.timestamp;
  const double decay = structure_t_ < 0 ? 0.0 : std::exp(-std::max(0.0, t_now - structure_t_) / o.structure_memory_s);
  structure_scans_ = structure_scans_ * decay + 1.0;
  const auto bin_of = [&](const Eigen::Vector2d& g) {
    const int64_t bx = static_cast<int64_t>(std::floor(g.x() / o.structure_bin_m));
    const int64_t by = static_cast<int64_t>(std::floor(g.y() / o.structure_bin_m));
    return std::pair<int64_t, int64_t>(bx, by);
  };
  const auto key = [](int64_t bx, int64_t by) { return (bx << 32) ^ (by & 0xffffffffLL); };
  // exp(-age / structure_memory_s) for a bin last hit at `when`: most bins were last hit by
  // the same earlier scan, so the factor of the latest `when` asked is kept (the same
  // value, computed once).
  double decay_when = std::numeric_limits<double>::quiet_NaN(), decay_factor = 1.0;
  const auto decay_since = [&](double when) {
    if (when != decay_when) {
      decay_when = when;
      decay_factor = std::exp(-std::max(0.0, t_now - when) / o.structure_memory_s);
    }
    return decay_factor;
  };
  const auto fraction = [&](int64_t k) {
    const auto it = structure_hits_.find(k);
    if (it == structure_hits_.end()) return 0.0;
    return it->second.first * decay_since(it->second.second) / structure_scans_;
  };
  if (o.structure_min_fraction > 0) {
    std::vector<int64_t> hit;
    hit.reserve(scan.ranges.size());
    for (size_t b = 0; b < scan.ranges.size(); ++b) {
      if (scan.Kind(b) != BeamKind::kHit) continue;
      const auto [bx, by] = bin_of(scan.laser_pose.ToParent(scan.Point(b)));
      hit.push_back(key(bx, by));
    }
    std::sort(hit.begin(), hit.end());
    hit.erase(std::unique(hit.begin(), hit.end()), hit.end());
    for (int64_t k : hit) {
      auto& [c, when] = structure_hits_[k];
      c = c * decay_since(when) + 1.0;
      when = t_now;
    }
    structure_t_ = t_now;
    // Forget bins no longer hit (their fraction under 1 %), now and then.
    if (++structure_prune_ % 64 == 0)
      for (auto it = structure_hits_.begin(); it != structure_hits_.end();)
        it = fraction(it->first) < 0.01 ? structure_hits_.erase(it) : std::next(it);
  }
  // What the grid says of a segment's returns: the fraction in cells observed free in the
  // last J scans, and whether most lie on long-lived structure (a bin or one of its 8
  // neighbours hit in structure_min_fraction of the recent scans). Both on demand, once
  // per segment: the rules below ask them of few segments (the leg-like ones, those that
  // continue a chain, the best segment of a person-like object), and the walk over a
  // segment's returns is most of the stage's time when every segment is asked
  // (docs/BENCHMARKS.md, bench grid with --leg-model).
  free_fraction_.assign(segments_.size(), -1.0);
  structure_.assign(segments_.size(), -1);
  const auto free_fraction = [&](size_t i) {
    if (free_fraction_[i] < 0) {
      int free_points = 0;
      for (const Eigen::Vector2d& q : segments_[i].points) {
        const CellIndex c = grid_.WorldToCell(scan.laser_pose.ToParent(q));
        if (grid_.Contains(c) && grid_.FreeCountExceeds(c, 0)) ++free_points;
      }
      free_fraction_[i] = static_cast<double>(free_points) / static_cast<double>(segments_[i].points.size());
    }
    return free_fraction_[i];
  };
  const auto on_structure_bins = [&](size_t i) -> bool {
    if (structure_[i] < 0) {
      int persistent_points = 0;
      if (o.structure_min_fraction > 0) {
        // Neighbouring returns often share a bin: its answer is kept for the next one.
        int64_t last_bx = 0, last_by = 0;
        bool last = false, have_last = false;
        for (const Eigen::Vector2d& q : segments_[i].points) {
          const auto [bx, by] = bin_of(scan.laser_pose.ToParent(q));
          if (!have_last || bx != last_bx || by != last_by) {
            double most = 0;
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) most = std::max(most, fraction(key(bx + dx, by + dy)));
            last = most >= o.structure_min_fraction;
            last_bx = bx, last_by = by, have_last = true;
          }
          persistent_points += last;
        }
      }
      structure_[i] = 2 * persistent_points > static_cast<int>(segments_[i].points.size());
    }
    return structure_[i] != 0;
  };
  // The person-likeness of the detector's objects: the best segment on each.
  std::vector<char> on_object(segments_.size(), 0);
  std::vector<int> best_segment(detection_.objects.size(), -1);
  for (size_t j = 0; j < detection_.objects.size(); ++j) {
    MovingObject& obj = detection_.objects[j];
    for (size_t i = 0; i < segments_.size(); ++i) {
      if (ExtentDistance(segments_[i].centroid, obj) > o.same_object_m) continue;
      on_object[i] = 1;
      if (!(obj.person_score >= segment_scores_[i])) obj.person_score = segment_scores_[i], best_segment[j] = static_cast<int>(i);
    }
  }
  // The anchors: the detector's objects of the last memory_s seconds, this scan's included.
  const double t = scan.timestamp;
  while (!anchors_.empty() && (anchors_.front().first < t - o.memory_s || anchors_.front().first > t))
    anchors_.pop_front();
  for (const MovingObject& obj : detection_.objects) anchors_.emplace_back(t, obj.centroid);
  legs_added_ = 0;
  // The chains of the last memory_s seconds; the detector's person-like objects start
  // reported ones (their clock restarts).
  std::vector<LegTrack> tracks;
  for (const LegTrack& k : leg_tracks_)
    if (k.seen >= t - o.memory_s && k.seen <= t) tracks.push_back(k);
  leg_tracks_.clear();
  const float thr = model.decision_threshold;
  const float chain_thr = thr + static_cast<float>(o.chain_score_offset);
  // (One on long-lived structure starts an unreported chain: a ghost on a chair leg.)
  for (size_t j = 0; j < detection_.objects.size(); ++j) {
    const MovingObject& obj = detection_.objects[j];
    if (obj.person_score >= thr) {
      // (A score >= thr came from a segment: best_segment[j] >= 0.)
      const bool structure = on_structure_bins(static_cast<size_t>(best_segment[j]));
      leg_tracks_.push_back({obj.centroid, t, t, o.detector_chains && !structure, obj.centroid, false, structure});
    }
  }
  if (!o.add_legs) return;
  const double reach2 = o.reach_m * o.reach_m;
  const double gate2 = o.track_gate_m * o.track_gate_m;
  const size_t detected = detection_.objects.size();
  std::vector<char> continued(tracks.size(), 0);
  for (size_t i = 0; i < segments_.size(); ++i) {
    if (on_object[i] || segment_scores_[i] < chain_thr) continue;
    const LaserSegment& s = segments_[i];
    const bool leg_like = segment_scores_[i] >= thr;
    // Near a moving person now or lately ...
    bool near = false;
    if (leg_like)
      for (const auto& a : anchors_) near = near || (a.second - s.centroid).squaredNorm() <= reach2;
    // ... or continuing a chain: the nearest of the last memory_s within the gate.
    int chained = -1;
    double best2 = gate2;
    if (o.track_gate_m > 0)
      for (size_t k = 0; k < tracks.size(); ++k) {
        const double d2 = (tracks[k].position - s.centroid).squaredNorm();
        if (d2 <= best2) best2 = d2, chained = static_cast<int>(k);
      }
    if (!leg_like && chained < 0) continue;
    MovingObject obj;
    obj.min = obj.max = scan.laser_pose.ToParent(s.points.front());
    for (const Eigen::Vector2d& q : s.points) {
      const Eigen::Vector2d g = scan.laser_pose.ToParent(q);
      obj.min = obj.min.cwiseMin(g);
      obj.max = obj.max.cwiseMax(g);
    }
    const bool structure = on_structure_bins(i);
    LegTrack next{s.centroid, t, t, false, s.centroid, false, structure};
    if (chained >= 0) {
      const LegTrack& k = tracks[chained];
      continued[chained] = 1;
      next.origin = k.origin;
      next.since = k.since;
      next.travelled = k.travelled || (o.min_travel_m > 0 && (s.centroid - k.origin).norm() >= o.min_travel_m);
      next.reported = k.reported && (o.track_max_s <= 0 || t - k.since <= o.track_max_s);
      // A reported chain stays on a segment of long-lived structure only when it was on
      // structure already or stands where it was (a person who stopped turns into
      // "structure" in place); one that steps onto structure left a person for a chair leg.
      if (structure && !k.structure && (s.centroid - k.position).norm() > o.same_object_m) next.reported = false;
    }
    // A new report (a fresh stance leg, a leg-like walker) never stands on long-lived
    // structure; a chain already reported continues on it (a person who stopped).
    if (!structure && near && free_fraction(i) >= o.min_free_fraction)
      next.reported = true, next.since = t;
    if (!structure && next.travelled && !next.reported && free_fraction(i) >= o.travel_min_free_fraction) {
      next.reported = true, next.since = t;
      next.origin = s.centroid, next.travelled = false;  // to be re-armed, it must travel again
    }
    // Two segments of one person side by side are both kept; one touching a leg added
    // this scan is the same object.
    bool same = false;
    for (size_t k = detected; k < detection_.objects.size(); ++k)
      same = same || ExtentDistance(s.centroid, detection_.objects[k]) <= o.same_object_m;
    leg_tracks_.push_back(next);
    if (!next.reported || same) continue;
    obj.centroid = s.centroid;
    obj.cells = static_cast<int>(s.points.size());
    obj.person_score = segment_scores_[i];
    obj.from_legs = true;
    obj.id = static_cast<int>(detection_.objects.size());
    detection_.objects.push_back(obj);
    ++legs_added_;
  }
  // A chain not continued this scan is remembered until memory_s has passed.
  for (size_t k = 0; k < tracks.size(); ++k)
    if (!continued[k]) leg_tracks_.push_back(tracks[k]);
}

std::vector<Eigen::Vector2d> LaserPipeline::Centroids() const {
  std::vector<Eigen::Vector2d> c;
  c.reserve(detection_.objects.size());
  for (const auto& o : detection_.objects) c.push_back(o.centroid);
  return c;
}

}  // namespace lookout::grid
