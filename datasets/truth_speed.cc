#include "datasets/truth_speed.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "common/disjoint_sets.h"
#include "common/invalid_option.h"

namespace lookout::datasets {

void TruthSpeedOptions::Validate() const {
  if (!(window_s > 0) || !std::isfinite(window_s)) ThrowInvalidOption("TruthSpeedOptions", "window_s", window_s, "must be > 0");
  if (!(min_span_fraction > 0 && min_span_fraction <= 1))
    ThrowInvalidOption("TruthSpeedOptions", "min_span_fraction", min_span_fraction, "must be in (0, 1]");
  if (!(link_m >= 0) || !std::isfinite(link_m)) ThrowInvalidOption("TruthSpeedOptions", "link_m", link_m, "must be >= 0 (0: off)");
  if (!(group_m >= 0) || !std::isfinite(group_m)) ThrowInvalidOption("TruthSpeedOptions", "group_m", group_m, "must be >= 0 (0: off)");
}

bool HasPersistentIds(const GroundTruth& gt) {
  const std::string& c = gt.id_column;
  return c == "id" || (c.size() > 3 && c.compare(c.size() - 3, 3, "_id") == 0);
}

namespace {

// One object in one scan: its time, odometry-frame position, and the labels it stands for.
struct Sample {
  double t;
  Eigen::Vector2d p;
  std::vector<GroundTruthPoint*> labels;
};

// A scan's labels in the odometry frame, grouped by single linkage closer than group_m
// (0: each label alone), each group at its mean.
std::vector<Sample> Groups(double t, const std::vector<std::pair<Eigen::Vector2d, GroundTruthPoint*>>& labels,
                           double group_m) {
  const int n = static_cast<int>(labels.size());
  const std::vector<int> root =
      SingleLinkageRoots(n, [&](int i, int j) { return (labels[i].first - labels[j].first).norm() < group_m; });
  std::map<int, Sample> by_root;
  for (int i = 0; i < n; ++i) {
    Sample& s = by_root.try_emplace(root[i], Sample{t, Eigen::Vector2d::Zero(), {}}).first->second;
    s.p += labels[i].first;
    s.labels.push_back(labels[i].second);
  }
  std::vector<Sample> out;
  for (auto& [r, s] : by_root) {
    s.p /= static_cast<double>(s.labels.size());
    out.push_back(std::move(s));
  }
  return out;
}

// Objects made by linking each scan's groups (never empty: only labelled scans) to the
// previous labelled scan's: mutual nearest neighbours within link_m (and at most window_s
// apart in time) continue one object.
std::vector<std::vector<Sample>> Linked(std::vector<std::vector<Sample>> scans, double link_m, double window_s) {
  std::vector<std::vector<Sample>> objects;
  std::vector<int> previous_object;  // for each group of the previous scan
  double previous_t = -std::numeric_limits<double>::infinity();
  const std::vector<Sample>* previous = nullptr;
  for (auto& groups : scans) {
    std::vector<int> object(groups.size(), -1);
    if (previous && groups[0].t - previous_t <= window_s && groups[0].t > previous_t) {
      const auto nearest = [](const Eigen::Vector2d& p, const std::vector<Sample>& in) {
        int best = -1;
        double d = std::numeric_limits<double>::infinity();
        for (size_t k = 0; k < in.size(); ++k)
          if (const double e = (in[k].p - p).norm(); e < d) d = e, best = static_cast<int>(k);
        return std::make_pair(best, d);
      };
      for (size_t i = 0; i < groups.size(); ++i) {
        const auto [j, d] = nearest(groups[i].p, *previous);
        if (j < 0 || d > link_m || nearest((*previous)[j].p, groups).first != static_cast<int>(i)) continue;
        object[i] = previous_object[j];
      }
    }
    for (size_t i = 0; i < groups.size(); ++i) {
      if (object[i] < 0) object[i] = static_cast<int>(objects.size()), objects.emplace_back();
      objects[object[i]].push_back(groups[i]);
    }
    previous_object = object;
    previous_t = groups[0].t;
    previous = &groups;
  }
  return objects;
}

}  // namespace

TruthSpeedReport EstimateTruthSpeeds(GroundTruth* gt, const std::vector<double>& stamps,
                                     const std::vector<Pose2D>& laser_poses, const TruthSpeedOptions& options) {
  options.Validate();
  TruthSpeedReport report;
  bool any_missing = false;
  for (const auto& [scan, points] : gt->by_scan)
    for (const auto& p : points) {
      if (std::isnan(p.speed_mps)) any_missing = true;
      else ++report.from_column;
    }
  if (!any_missing) return report;
  const bool by_id = HasPersistentIds(*gt);
  if (!by_id && options.link_m <= 0)
    throw std::invalid_argument(
        "the ground truth has no speed_mps column, and its labels carry no id that follows one object from scan to "
        "scan (" + (gt->id_column.empty() ? std::string("no id column: rows are numbered per scan")
                                          : "'" + gt->id_column + "' numbers the labels of each scan") +
        "): the speeds cannot be estimated (link them: --gt-speed-link)");

  std::vector<std::vector<Sample>> objects;
  {
    std::map<int64_t, std::vector<Sample>> by_object;   // persistent ids
    std::vector<std::vector<Sample>> scans;             // groups of each labelled scan, to link
    for (auto& [scan, points] : gt->by_scan) {
      std::vector<std::pair<Eigen::Vector2d, GroundTruthPoint*>> labels;
      const bool known = scan >= 0 && scan < static_cast<int64_t>(stamps.size()) &&
                         scan < static_cast<int64_t>(laser_poses.size()) && std::isfinite(stamps[scan]);
      for (auto& p : points) {
        if (!known) {
          if (std::isnan(p.speed_mps)) ++report.unknown;
          continue;
        }
        const Eigen::Vector2d world =
            gt->frame == GroundTruthFrame::kLaser ? laser_poses[scan].ToParent(p.position) : p.position;
        if (by_id) by_object[p.object_id].push_back({stamps[scan], world, {&p}});
        else labels.emplace_back(world, &p);
      }
      if (!by_id && !labels.empty()) scans.push_back(Groups(stamps[scan], labels, options.group_m));
    }
    if (by_id) {
      for (auto& [id, samples] : by_object) objects.push_back(std::move(samples));
    } else {
      // Linking needs the scans in time order (a log's timestamps may not be).
      std::stable_sort(scans.begin(), scans.end(), [](const auto& a, const auto& b) { return a[0].t < b[0].t; });
      objects = Linked(std::move(scans), options.link_m, options.window_s);
    }
  }

  const double half = options.window_s / 2, min_span = options.min_span_fraction * options.window_s;
  for (auto& samples : objects) {
    std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });
    size_t lo = 0, hi = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
      const double t = samples[i].t;
      while (samples[lo].t < t - half) ++lo;
      if (hi < i) hi = i;
      while (hi + 1 < samples.size() && samples[hi + 1].t <= t + half) ++hi;
      const double span = samples[hi].t - samples[lo].t;
      const bool measured = span >= min_span && span > 0;
      const double speed = measured ? (samples[hi].p - samples[lo].p).norm() / span : 0.0;
      for (GroundTruthPoint* label : samples[i].labels) {
        if (!std::isnan(label->speed_mps)) continue;
        if (measured) label->speed_mps = speed, ++report.estimated;
        else ++report.unknown;
      }
    }
  }
  return report;
}

}  // namespace lookout::datasets
