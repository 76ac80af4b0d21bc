#include "detect/grid/object_evidence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "common/invalid_option.h"

namespace lookout::grid {

void ObjectEvidenceOptions::Validate() const {
  auto bad = [](const char* field, double v, const char* why) { ThrowInvalidOption("ObjectEvidenceOptions", field, v, why); };
  if (!(merge_distance_m >= 0) || !std::isfinite(merge_distance_m)) bad("merge_distance_m", merge_distance_m, "must be >= 0");
  if (!(merge_max_extent_m > 0) || !std::isfinite(merge_max_extent_m))
    bad("merge_max_extent_m", merge_max_extent_m, "must be > 0");
  if (!(track_motion_min_step_m >= 0) || !std::isfinite(track_motion_min_step_m))
    bad("track_motion_min_step_m", track_motion_min_step_m, "must be >= 0");
  if (!(coast_report_s >= 0) || !std::isfinite(coast_report_s)) bad("coast_report_s", coast_report_s, "must be >= 0");
  if (!(coast_radius_m > 0) || !std::isfinite(coast_radius_m)) bad("coast_radius_m", coast_radius_m, "must be > 0");
  if (coast_min_returns < 1) bad("coast_min_returns", coast_min_returns, "must be >= 1");
  if (!(coast_min_fresh_fraction >= 0 && coast_min_fresh_fraction <= 1))
    bad("coast_min_fresh_fraction", coast_min_fresh_fraction, "must lie in [0, 1]");
  if (!(coast_clear_m >= 0) || !std::isfinite(coast_clear_m)) bad("coast_clear_m", coast_clear_m, "must be >= 0");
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

int ReportCoastingTracks(MovingDetection& detection, const std::vector<Track>& tracks, const LaserScan& scan,
                         const OccupancyGrid& grid, const ObjectEvidenceOptions& o, double accel_noise) {
  if (o.coast_report_s <= 0) return 0;
  const double t = scan.timestamp;
  const double r2 = o.coast_radius_m * o.coast_radius_m;
  const int n = static_cast<int>(scan.ranges.size());
  const double turn = scan.angle_increment > 0 ? 2 * M_PI / scan.angle_increment : 0.0;  // beams a full turn
  int added = 0;
  for (const Track& track : tracks) {
    if (!track.confirmed || !track.moving || track.measured || t - track.last_measurement > o.coast_report_s) continue;
    const Eigen::Vector2d at = ObjectTracker::Predict(track, t, accel_noise).position;
    const Eigen::Vector2d local = scan.laser_pose.ToLocal(at);
    // Only the beams of the sector that the disc of coast_radius_m around the prediction
    // subtends can return inside it (one beam more each side against rounding; the
    // distance test below decides). A laser inside the disc: every beam.
    const double range = local.norm();
    int lo = 0, hi = n - 1;
    if (range > o.coast_radius_m && scan.angle_increment > 0) {
      const double half = std::asin(o.coast_radius_m / range);
      double a = std::atan2(local.y(), local.x()) - scan.start_angle;
      a -= 2 * M_PI * std::floor(a / (2 * M_PI));  // [0, 2 pi): bearings past a full turn wrap below
      lo = static_cast<int>(std::floor((a - half) / scan.angle_increment)) - 1;
      hi = static_cast<int>(std::ceil((a + half) / scan.angle_increment)) + 1;
    }
    MovingObject obj;
    obj.min = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    obj.max = -obj.min;
    std::vector<CellIndex> cells;
    int near = 0;
    const auto visit = [&](int b) {
      if (b < 0 || b >= n || scan.Kind(b) != BeamKind::kHit) return;
      if (std::abs(scan.ranges[b] - range) > o.coast_radius_m) return;
      const Eigen::Vector2d p = scan.Point(b);
      if ((p - local).squaredNorm() > r2) return;
      ++near;
      // Something stands where the grid saw free floor within the last J scans.
      const Eigen::Vector2d g = scan.laser_pose.ToParent(p);
      const CellIndex c = grid.WorldToCell(g);
      if (!grid.Contains(c) || !grid.FreeCountExceeds(c, 0)) return;
      obj.centroid += g;
      obj.min = obj.min.cwiseMin(g);
      obj.max = obj.max.cwiseMax(g);
      cells.push_back(c);
    };
    for (int b = lo; b <= hi; ++b) {
      visit(b);
      // A scan of a full turn or more: the sector's beams one turn on (or back), which its
      // first pass, between 0 and 2 pi from the start, left out. Each beam once.
      const int wrapped = b < 0 ? b + static_cast<int>(std::lround(turn)) : b >= n ? b - static_cast<int>(std::lround(turn)) : -1;
      if (turn > 0 && wrapped >= 0 && wrapped < n && (wrapped < lo || wrapped > hi)) visit(wrapped);
    }
    if (static_cast<int>(cells.size()) < o.coast_min_returns ||
        static_cast<double>(cells.size()) < o.coast_min_fresh_fraction * near)
      continue;
    obj.centroid /= static_cast<double>(cells.size());
    if (std::any_of(detection.objects.begin(), detection.objects.end(),
                    [&](const MovingObject& b) { return ExtentDistance(obj.centroid, b) < o.coast_clear_m; }))
      continue;
    std::sort(cells.begin(), cells.end(), [](const CellIndex& a, const CellIndex& b) {
      return a.y != b.y ? a.y < b.y : a.x < b.x;
    });
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    obj.cells = static_cast<int>(cells.size());
    obj.coasted = 1;
    obj.id = static_cast<int>(detection.objects.size());
    detection.objects.push_back(obj);
    detection.moving_cells.insert(detection.moving_cells.end(), cells.begin(), cells.end());
    ++added;
  }
  return added;
}

}  // namespace lookout::grid
