#include "detect/grid/object_evidence.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace lookout::grid {

void ObjectEvidenceOptions::Validate() const {
  auto bad = [](const char* field, double v, const char* why) {
    std::ostringstream s;
    s << "ObjectEvidenceOptions." << field << " = " << v << ": " << why;
    throw std::invalid_argument(s.str());
  };
  if (!(merge_distance_m >= 0) || !std::isfinite(merge_distance_m)) bad("merge_distance_m", merge_distance_m, "must be >= 0");
  if (!(merge_max_extent_m > 0) || !std::isfinite(merge_max_extent_m))
    bad("merge_max_extent_m", merge_max_extent_m, "must be > 0");
  if (!(track_motion_min_step_m >= 0) || !std::isfinite(track_motion_min_step_m))
    bad("track_motion_min_step_m", track_motion_min_step_m, "must be >= 0");
}

double SensorStep(const Pose2D& from, const Pose2D& to) {
  const double turn = std::atan2(std::sin(to.theta - from.theta), std::cos(to.theta - from.theta));
  return std::max(std::hypot(to.x - from.x, to.y - from.y), std::abs(turn));
}

namespace {

double Gap(const MovingObject& a, const MovingObject& b) {
  const double dx = std::max({0.0, a.min.x() - b.max.x(), b.min.x() - a.max.x()});
  const double dy = std::max({0.0, a.min.y() - b.max.y(), b.min.y() - a.max.y()});
  return std::hypot(dx, dy);
}

}  // namespace

int MergeFragments(std::vector<MovingObject>& objects, double merge_distance_m, double merge_max_extent_m) {
  if (merge_distance_m <= 0 || objects.size() < 2) return 0;
  int merged = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (size_t i = 0; i < objects.size() && !changed; ++i)
      for (size_t j = i + 1; j < objects.size() && !changed; ++j) {
        MovingObject& a = objects[i];
        const MovingObject& b = objects[j];
        if (Gap(a, b) > merge_distance_m) continue;
        const Eigen::Vector2d lo = a.min.cwiseMin(b.min), hi = a.max.cwiseMax(b.max);
        if ((hi - lo).maxCoeff() > merge_max_extent_m) continue;
        const double n = a.cells + b.cells;
        a.centroid = (a.centroid * a.cells + b.centroid * b.cells) / n;
        a.min = lo, a.max = hi;
        a.cells += b.cells;
        a.coasted = std::min(a.coasted, b.coasted);
        objects.erase(objects.begin() + static_cast<long>(j));
        ++merged;
        changed = true;
      }
  }
  for (size_t i = 0; i < objects.size(); ++i) objects[i].id = static_cast<int>(i);
  return merged;
}

int KeepMovingTracks(MovingDetection& detection, const std::vector<Track>& tracks, double cell_margin_m,
                     const OccupancyGrid& grid) {
  std::vector<char> keep(detection.objects.size(), 0);
  for (const Track& t : tracks)
    if (t.moving && t.measurement_index >= 0 && t.measurement_index < static_cast<int>(keep.size()))
      keep[t.measurement_index] = 1;
  std::vector<MovingObject> kept;
  for (size_t i = 0; i < detection.objects.size(); ++i)
    if (keep[i]) kept.push_back(detection.objects[i]);
  const int held = static_cast<int>(detection.objects.size() - kept.size());
  if (held == 0) return 0;
  for (size_t i = 0; i < kept.size(); ++i) kept[i].id = static_cast<int>(i);
  std::vector<CellIndex> cells;
  for (const CellIndex& c : detection.moving_cells) {
    const Eigen::Vector2d p = grid.CellCenter(c);
    for (const MovingObject& o : kept)
      if ((p.array() >= o.min.array() - cell_margin_m).all() && (p.array() <= o.max.array() + cell_margin_m).all()) {
        cells.push_back(c);
        break;
      }
  }
  detection.moving_cells = std::move(cells);
  detection.objects = std::move(kept);
  return held;
}

}  // namespace lookout::grid
