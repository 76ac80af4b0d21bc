#include "detect/grid/moving_object_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include "common/disjoint_sets.h"
#include "common/invalid_option.h"

namespace lookout::grid {
namespace {

[[noreturn]] void Bad(const char* field, double value, const char* want) {
  ThrowInvalidOption("MovingObjectOptions", field, value, want);
}

// Per beam of `scan`: its return in the laser frame and 1 when it is a hit (else 0 and the
// origin).
void ReturnPoints(const LaserScan& scan, std::vector<Eigen::Vector2d>* p, std::vector<char>* hit) {
  const int nb = static_cast<int>(scan.ranges.size());
  p->assign(nb, Eigen::Vector2d::Zero());
  hit->assign(nb, 0);
  for (int i = 0; i < nb; ++i) {
    if (scan.Kind(i) != BeamKind::kHit) continue;
    (*p)[i] = scan.Point(i);
    (*hit)[i] = 1;
  }
}

// Adds the cell centred at p to the object's sum of centres (the centroid once divided by
// the count), extent and count.
void AddCell(MovingObject& o, const Eigen::Vector2d& p) {
  if (o.cells == 0) o.min = o.max = p;
  o.centroid += p;
  o.min = o.min.cwiseMin(p);
  o.max = o.max.cwiseMax(p);
  ++o.cells;
}

// The extent of a set of cells as seen from the laser: along the line of sight (range) and
// across it (bearing times the mean range), bearings relative to the first cell's.
struct SightExtent {
  Eigen::Vector2d ref{1, 0};
  double r_min = 0, r_max = 0, a_min = 0, a_max = 0, r_sum = 0;
  int n = 0;
  void Add(const Eigen::Vector2d& d) {
    const double r = d.norm();
    if (n == 0) {
      if (r > 0) ref = d / r;
      r_min = r_max = r;
    }
    const double a = std::atan2(ref.x() * d.y() - ref.y() * d.x(), ref.dot(d));
    r_min = std::min(r_min, r), r_max = std::max(r_max, r);
    a_min = std::min(a_min, a), a_max = std::max(a_max, a);
    r_sum += r;
    ++n;
  }
  double Depth() const { return r_max - r_min; }
  double Lateral() const { return n > 0 ? r_sum / n * (a_max - a_min) : 0.0; }
};

// A surface seen at grazing incidence: the cells of one scan spread along the line of sight
// (successive beams hit it further and further away and cross its own cells free on the
// way, so Eq. 3 marks them), not across it as on a person's legs.
bool Grazing(const SightExtent& e, const MovingObjectOptions& o) {
  return o.max_depth_m > 0 && e.n > 1 && e.Depth() > o.max_depth_m && e.Depth() > o.depth_ratio * e.Lateral();
}

}  // namespace

void MovingObjectOptions::Validate() const {
  if (ratio_n < 0) Bad("ratio_n", ratio_n, "must be >= 0");
  if (static_neighbour_radius < 0 || static_neighbour_radius > 10)
    Bad("static_neighbour_radius", static_neighbour_radius, "must lie in [0, 10] cells");
  if (!(cluster_distance_m > 0.0) || !std::isfinite(cluster_distance_m))
    Bad("cluster_distance_m", cluster_distance_m, "must be > 0");
  if (min_cells < 1) Bad("min_cells", min_cells, "must be >= 1");
  if (!(track_gate_m >= 0.0) || !std::isfinite(track_gate_m))
    Bad("track_gate_m", track_gate_m, "must be >= 0");
  if (track_min_cells < 1 || track_min_cells > min_cells)
    Bad("track_min_cells", track_min_cells, "must lie in [1, min_cells]");
  if (!(static_min_probability >= 0.5 && static_min_probability < 1.0))
    Bad("static_min_probability", static_min_probability, "must lie in [0.5, 1)");
  if (!(continue_gate_m >= 0.0) || !std::isfinite(continue_gate_m))
    Bad("continue_gate_m", continue_gate_m, "must be >= 0");
  if (continue_max_scans < 1) Bad("continue_max_scans", continue_max_scans, "must be >= 1");
  if (continue_min_free < 0 || continue_min_free > 16)
    Bad("continue_min_free", continue_min_free, "must lie in [0, 16] scans");
  if (!(continue_min_step_m >= 0.0) || !std::isfinite(continue_min_step_m))
    Bad("continue_min_step_m", continue_min_step_m, "must be >= 0");
  if (still_min_age < 0) Bad("still_min_age", still_min_age, "must be >= 0");
  if (!(max_step_m > 0.0) || !std::isfinite(max_step_m)) Bad("max_step_m", max_step_m, "must be > 0");
  if (static_min_occupied < 1 || static_min_occupied > 16)
    Bad("static_min_occupied", static_min_occupied, "must lie in [1, 16] scans");
  if (!(max_depth_m >= 0.0) || !std::isfinite(max_depth_m)) Bad("max_depth_m", max_depth_m, "must be >= 0");
  if (!(depth_ratio >= 0.0) || !std::isfinite(depth_ratio)) Bad("depth_ratio", depth_ratio, "must be >= 0");
  if (lost_max_scans < 0) Bad("lost_max_scans", lost_max_scans, "must be >= 0");
  if (!(lost_gate_growth_m >= 0.0) || !std::isfinite(lost_gate_growth_m))
    Bad("lost_gate_growth_m", lost_gate_growth_m, "must be >= 0");
  if (min_support_cells < 0) Bad("min_support_cells", min_support_cells, "must be >= 0");
  if (!(split_min_separation_m >= 0.0) || !std::isfinite(split_min_separation_m))
    Bad("split_min_separation_m", split_min_separation_m, "must be >= 0");
  if (!(max_incidence_deg >= 0.0 && max_incidence_deg < 90.0))
    Bad("max_incidence_deg", max_incidence_deg, "must lie in [0, 90) degrees");
  if (blob_min_cells < 0) Bad("blob_min_cells", blob_min_cells, "must be >= 0");
  if (blob_confirm_scans < 1) Bad("blob_confirm_scans", blob_confirm_scans, "must be >= 1");
  if (!(blob_link_m > 0.0) || !std::isfinite(blob_link_m)) Bad("blob_link_m", blob_link_m, "must be > 0");
  if (!(blob_max_width_m >= 0.0) || !std::isfinite(blob_max_width_m))
    Bad("blob_max_width_m", blob_max_width_m, "must be >= 0");
  if (!(blob_min_jump_m >= 0.0) || !std::isfinite(blob_min_jump_m))
    Bad("blob_min_jump_m", blob_min_jump_m, "must be >= 0");
  if (!(recede_max_m >= 0.0) || !std::isfinite(recede_max_m)) Bad("recede_max_m", recede_max_m, "must be >= 0");
  if (!(recede_min_m >= 0.0) || !std::isfinite(recede_min_m)) Bad("recede_min_m", recede_min_m, "must be >= 0");
  if (!(recede_min_range_m >= 0.0) || !std::isfinite(recede_min_range_m))
    Bad("recede_min_range_m", recede_min_range_m, "must be >= 0");
  if (!(recede_max_step_m >= 0.0) || !std::isfinite(recede_max_step_m))
    Bad("recede_max_step_m", recede_max_step_m, "must be >= 0");
  if (!(recede_max_turn_rad >= 0.0) || !std::isfinite(recede_max_turn_rad))
    Bad("recede_max_turn_rad", recede_max_turn_rad, "must be >= 0");
  if (!(blob_min_range_m >= 0.0) || !std::isfinite(blob_min_range_m))
    Bad("blob_min_range_m", blob_min_range_m, "must be >= 0");
  if (!(blob_static_radius_m >= 0.0) || !std::isfinite(blob_static_radius_m))
    Bad("blob_static_radius_m", blob_static_radius_m, "must be >= 0");
  if (incidence_window < 1 || incidence_window > 16) Bad("incidence_window", incidence_window, "must lie in [1, 16] beams");
  if (!(incidence_link >= 1.0) || !std::isfinite(incidence_link)) Bad("incidence_link", incidence_link, "must be >= 1");
}

std::vector<char> MovingObjectDetector::GrazingBeams(const LaserScan& scan, double max_incidence_deg, int window,
                                                     double link) {
  const int nb = static_cast<int>(scan.ranges.size());
  std::vector<char> grazing(nb, 0);
  if (max_incidence_deg <= 0 || nb < 3) return grazing;
  const double spacing = link * std::abs(scan.angle_increment);  // per metre of range
  const double sin_max = std::sin(max_incidence_deg * std::numbers::pi / 180.0);
  std::vector<Eigen::Vector2d> p;
  std::vector<char> hit;
  ReturnPoints(scan, &p, &hit);
  // Consecutive hits i, i + 1 on one surface: apart by at most link beam spacings at the
  // nearer range (a depth jump, a leg in front of a wall, is farther).
  std::vector<char> joined(nb, 0);
  for (int i = 0; i + 1 < nb; ++i) {
    if (!hit[i] || !hit[i + 1]) continue;
    const double r = std::min(scan.ranges[i], scan.ranges[i + 1]);
    joined[i] = (p[i + 1] - p[i]).norm() <= spacing * r;
  }
  for (int i = 0; i < nb; ++i) {
    if (!hit[i]) continue;
    // The run of joined returns around i, at most `window` on each side; both sides needed
    // (the end of a surface, an edge, is not judged).
    int lo = i, hi = i;
    while (lo > 0 && i - lo < window && joined[lo - 1]) --lo;
    while (hi + 1 < nb && hi - i < window && joined[hi]) ++hi;
    if (lo == i || hi == i) continue;
    // The surface direction: principal axis of the run's points.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int j = lo; j <= hi; ++j) mean += p[j];
    mean /= hi - lo + 1;
    double sxx = 0, sxy = 0, syy = 0;
    for (int j = lo; j <= hi; ++j) {
      const Eigen::Vector2d d = p[j] - mean;
      sxx += d.x() * d.x(), sxy += d.x() * d.y(), syy += d.y() * d.y();
    }
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
    const Eigen::Vector2d tangent(std::cos(angle), std::sin(angle));
    // Incidence a from the normal: the beam's component along the surface is sin a.
    grazing[i] = std::abs(tangent.dot(p[i].normalized())) > sin_max;
  }
  return grazing;
}

namespace {

int64_t CellKey(const CellIndex& c) { return (static_cast<int64_t>(c.x) << 32) ^ (c.y & 0xffffffffLL); }

// The cell the grid puts the return of beam b in (occupancy_grid.cc, InsertScan).
CellIndex ReturnCell(const OccupancyGrid& grid, const LaserScan& scan, size_t b) {
  const double inv_res = 1.0 / grid.options().resolution_m;
  const double sx = (scan.laser_pose.x - grid.options().origin_x_m) * inv_res;
  const double sy = (scan.laser_pose.y - grid.options().origin_y_m) * inv_res;
  const double a = scan.laser_pose.theta + scan.Angle(b), r = scan.ranges[b];
  return {static_cast<int>(std::floor(sx + r * std::cos(a) * inv_res)),
          static_cast<int>(std::floor(sy + r * std::sin(a) * inv_res))};
}

}  // namespace

void MovingObjectDetector::MarkGrazingCells(const OccupancyGrid& grid, const LaserScan& scan) {
  const auto& hits = grid.HitCells();
  grazing_hit_.assign(hits.size(), 0);
  if (options_.max_incidence_deg <= 0 || hits.empty()) return;
  const std::vector<char> grazing =
      GrazingBeams(scan, options_.max_incidence_deg, options_.incidence_window, options_.incidence_link);
  // Each hit cell: 1 = only grazing beams seen ending in it so far, 2 = a beam that is not.
  std::vector<std::pair<int64_t, int>> index(hits.size());
  for (size_t i = 0; i < hits.size(); ++i) index[i] = {CellKey(hits[i]), static_cast<int>(i)};
  std::sort(index.begin(), index.end());
  std::vector<char> state(hits.size(), 0);
  for (size_t b = 0; b < scan.ranges.size(); ++b) {
    if (scan.Kind(b) != BeamKind::kHit) continue;
    const int64_t k = CellKey(ReturnCell(grid, scan, b));
    const auto it = std::lower_bound(index.begin(), index.end(), std::pair<int64_t, int>(k, -1));
    if (it == index.end() || it->first != k) continue;
    char& s = state[static_cast<size_t>(it->second)];
    s = grazing[b] ? std::max<char>(s, 1) : 2;
  }
  for (size_t i = 0; i < hits.size(); ++i) grazing_hit_[i] = state[i] == 1;
}

std::vector<char> MovingObjectDetector::BlobBeams(const LaserScan& scan, double link_m, double max_width_m,
                                                  double min_jump_m) {
  const int nb = static_cast<int>(scan.ranges.size());
  std::vector<char> blob(nb, 0);
  std::vector<Eigen::Vector2d> p;
  std::vector<char> hit;
  ReturnPoints(scan, &p, &hit);
  // Does beam j (beside a run whose nearest end is at range r) let the run stand out? A
  // beam without a return does; the scan's edges do not (nothing is known beyond them).
  const auto behind = [&](int j, double r) {
    if (j < 0 || j >= nb) return false;
    return !hit[j] || scan.ranges[j] >= r + min_jump_m;
  };
  for (int i = 0; i < nb;) {
    if (!hit[i]) {
      ++i;
      continue;
    }
    int end = i;  // the run of linked returns i..end
    while (end + 1 < nb && hit[end + 1] && (p[end + 1] - p[end]).norm() <= link_m) ++end;
    if ((p[end] - p[i]).norm() <= max_width_m && behind(i - 1, scan.ranges[i]) &&
        behind(end + 1, scan.ranges[end]))
      std::fill(blob.begin() + i, blob.begin() + end + 1, 1);
    i = end + 1;
  }
  return blob;
}

void MovingObjectDetector::MarkBlobCells(const OccupancyGrid& grid, const LaserScan& scan) {
  blob_cells_.clear();
  const std::vector<char> blob =
      BlobBeams(scan, options_.blob_link_m, options_.blob_max_width_m, options_.blob_min_jump_m);
  receding_cells_.clear();
  const double res = grid.options().resolution_m;
  // The laser's step since the previous scan (recede_max_step_m); the first scan has none.
  const Pose2D& pose = scan.laser_pose;
  const bool small_step =
      has_last_laser_ && std::hypot(pose.x - last_laser_.x, pose.y - last_laser_.y) <= options_.recede_max_step_m &&
      std::abs(std::remainder(pose.theta - last_laser_.theta, 2 * std::numbers::pi)) <= options_.recede_max_turn_rad;
  last_laser_ = pose;
  has_last_laser_ = true;
  for (size_t b = 0; b < blob.size(); ++b) {
    if (!blob[b]) continue;
    const CellIndex c = ReturnCell(grid, scan, b);
    blob_cells_.push_back(CellKey(c));
    if (options_.recede_max_m <= 0 || !small_step || scan.ranges[b] < options_.recede_min_range_m) continue;
    // The cells this beam crossed free in front of its return, recede_min_m..recede_max_m.
    const double a = scan.laser_pose.theta + scan.Angle(b), r = scan.ranges[b];
    const Eigen::Vector2d laser(scan.laser_pose.x, scan.laser_pose.y), dir(std::cos(a), std::sin(a));
    bool vacated = false;
    for (double d = options_.recede_min_m; d <= options_.recede_max_m && d < r && !vacated; d += 0.5 * res) {
      const CellIndex q = grid.WorldToCell(laser + (r - d) * dir);
      vacated = q != c && grid.OccupiedCount(q) > 0;
    }
    if (vacated) receding_cells_.push_back(c);
  }
  const auto by_key = [](const CellIndex& u, const CellIndex& v) { return CellKey(u) < CellKey(v); };
  std::sort(receding_cells_.begin(), receding_cells_.end(), by_key);
  receding_cells_.erase(std::unique(receding_cells_.begin(), receding_cells_.end()), receding_cells_.end());
  std::sort(blob_cells_.begin(), blob_cells_.end());
  blob_cells_.erase(std::unique(blob_cells_.begin(), blob_cells_.end()), blob_cells_.end());
}

int MovingObjectDetector::ChainBlob(const Eigen::Vector2d& centroid, double gate2,
                                    std::vector<std::pair<Eigen::Vector2d, int>>* next) const {
  int scans = 1;
  for (const auto& [c, n] : blob_chains_)
    if ((c - centroid).squaredNorm() <= gate2) scans = std::max(scans, n + 1);
  next->emplace_back(centroid, scans);
  return scans;
}

MovingObjectDetector::MovingObjectDetector(const MovingObjectOptions& options)
    : options_(options) {
  options_.Validate();
}

bool MovingObjectDetector::IsMoving(const OccupancyGrid& grid, CellIndex c, int ratio_n) {
  // Eq. 3: sigma_k(i) > N mu_k(i) and OG_k(i) > 0.5 (log-odds > 0).
  if (!grid.Occupied(c)) return false;
  return grid.FreeCountExceeds(c, ratio_n * grid.OccupiedCount(c));
}

bool MovingObjectDetector::StillObject(const Previous& q) const {
  // Its velocity counts once it has been associated still_min_age times (0: from birth,
  // when it is 0: a new object must move in its second scan to be kept on weak evidence).
  return q.age >= options_.still_min_age && q.velocity.norm() < options_.continue_min_step_m;
}

MovingDetection MovingObjectDetector::DetectImpl(const OccupancyGrid& grid, const Eigen::Vector2d* laser,
                                                 const LaserScan* scan) {
  MovingDetection out;
  const int n = options_.ratio_n;
  if (scan != nullptr && options_.max_incidence_deg > 0) {
    MarkGrazingCells(grid, *scan);
  } else {
    grazing_hit_.assign(grid.HitCells().size(), 0);
  }
  blob_cells_.clear();
  receding_cells_.clear();
  if (scan != nullptr && options_.blob_min_cells > 0) MarkBlobCells(grid, *scan);
  candidates_.clear();
  for (size_t i = 0; i < grid.HitCells().size(); ++i)
    if (!grazing_hit_[i]) candidates_.push_back(grid.HitCells()[i]);
  out.grazing_cells = static_cast<int>(grid.HitCells().size() - candidates_.size());
  if (options_.candidates == CandidateCells::kAllObserved) {
    if (!grid.options().collect_observed_occupied)
      throw std::invalid_argument(
          "MovingObjectOptions.candidates = all-observed needs the grid option "
          "collect_observed_occupied");
    candidates_.insert(candidates_.end(), grid.ObservedOccupiedCells().begin(),
                       grid.ObservedOccupiedCells().end());
  }
  out.candidates = static_cast<int>(candidates_.size());
  if (options_.static_rule != StaticNeighbourRule::kConfident &&
      options_.static_min_occupied > grid.options().history_scans)
    throw std::invalid_argument("MovingObjectOptions.static_min_occupied = " +
                                std::to_string(options_.static_min_occupied) +
                                ": exceeds the grid's history_scans (J = " +
                                std::to_string(grid.options().history_scans) + ")");

  const int r = options_.static_neighbour_radius;
  const int max_free = options_.static_max_free;
  // The quantised log-odds a static neighbour needs (> 0 in any case).
  const double l_static = OccupancyGrid::LogOddsFromProbability(options_.static_min_probability);
  const int q_static = std::max(1, static_cast<int>(std::ceil(l_static / OccupancyGrid::kLogOddsStep - 1e-9)));
  const auto rule = options_.static_rule;
  const int min_occ = options_.static_min_occupied;
  // Is neighbour q static structure? kConfident reads SPEC §3's "static occupied cell" as
  // a confidently occupied, non-moving cell; but a walker's own cells from the previous
  // scans are confidently occupied too after a few hits and can veto the walker.
  // kPersistent asks for occupancy that has lasted: hit in several of the last J scans
  // (on a moving robot a wall's hits spread over more cells, so few reach it: kEither).
  const auto is_static = [&](CellIndex q) {
    const int lq = grid.QuantizedLogOdds(q);
    if (lq <= 0) return false;
    const int occupied = grid.OccupiedCount(q);
    if (grid.FreeCountExceeds(q, n * occupied)) return false;  // Eq. 3-moving
    const bool confident = lq >= q_static && (max_free < 0 || !grid.FreeCountExceeds(q, max_free));
    const bool persistent = occupied >= min_occ;
    switch (rule) {
      case StaticNeighbourRule::kConfident: return confident;
      case StaticNeighbourRule::kPersistent: return persistent;
      case StaticNeighbourRule::kEither: return confident || persistent;
    }
    return false;
  };
  const auto near_static_within = [&](CellIndex c, int radius) {
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx)
        if ((dx != 0 || dy != 0) && is_static({c.x + dx, c.y + dy})) return true;
    return false;
  };
  const auto near_static = [&](CellIndex c) { return near_static_within(c, r); };
  for (const CellIndex& c : candidates_) {
    if (!IsMoving(grid, c, n)) continue;
    ++out.eq3_moving;
    // Static-neighbour filter (SPEC §3): a moving cell touching static structure is
    // most likely noise on that structure.
    if (near_static(c)) {
      ++out.relabelled_static;
      continue;
    }
    out.moving_cells.push_back(c);
  }
  // Returns of receding blobs (recede_max_m) that Eq. 3 does not mark, filtered alike.
  for (const CellIndex& c : receding_cells_) {
    if (!grid.Occupied(c) || IsMoving(grid, c, n) || near_static(c)) continue;
    out.moving_cells.push_back(c);
    ++out.receding;
  }

  // Euclidean clustering, single linkage at cluster_distance_m: sort by x so that each
  // cell is compared only with the cells within the distance along x.
  const auto& cells = out.moving_cells;
  const int m = static_cast<int>(cells.size());
  order_.resize(m);
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return cells[a].x < cells[b].x; });
  parent_.resize(m);
  std::iota(parent_.begin(), parent_.end(), 0);
  const double d_cells = options_.cluster_distance_m / grid.options().resolution_m;
  const double d2 = d_cells * d_cells;
  for (int a = 0; a < m; ++a) {
    const CellIndex& p = cells[order_[a]];
    for (int b = a + 1; b < m; ++b) {
      const CellIndex& q = cells[order_[b]];
      const double dx = q.x - p.x;
      if (dx > d_cells) break;
      const double dy = q.y - p.y;
      if (dx * dx + dy * dy <= d2) {
        const int ra = FindRoot(parent_, order_[a]), rb = FindRoot(parent_, order_[b]);
        if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
  }
  // Group in order of each cluster's first cell so that ids are deterministic.
  std::vector<int> slot(m, -1);
  std::vector<MovingObject> objects;
  std::vector<SightExtent> sight;  // per object, with a laser position
  const bool shape_test = laser != nullptr && options_.max_depth_m > 0;
  for (int i = 0; i < m; ++i) {
    const int root = FindRoot(parent_, i);
    if (slot[root] < 0) {
      slot[root] = static_cast<int>(objects.size());
      objects.emplace_back();
      sight.emplace_back();
    }
    const Eigen::Vector2d p = grid.CellCenter(cells[i]);
    if (shape_test) sight[slot[root]].Add(p - *laser);
    AddCell(objects[slot[root]], p);
  }
  // Where each object of the previous scan should be now: constant velocity (one scan's
  // displacement) or, without prediction, where it was.
  std::vector<Eigen::Vector2d> predicted;
  for (const Previous& q : previous_)
    predicted.push_back(options_.predict_velocity ? Eigen::Vector2d(q.centroid + q.velocity) : q.centroid);
  // Which object each moving cell belongs to (clusters, then their parts after a split).
  std::vector<int> cell_object(m);
  for (int i = 0; i < m; ++i) cell_object[i] = slot[FindRoot(parent_, i)];
  // Split: two walkers passing each other within cluster_distance_m make one cluster; when
  // the predictions of two moving objects of the previous scan that were apart lie in it,
  // each cell goes to the nearest prediction (the objects' sums, not yet their means).
  if (options_.split_min_separation_m > 0 && predicted.size() >= 2) {
    const double margin = 0.5 * options_.cluster_distance_m;
    const double sep2 = options_.split_min_separation_m * options_.split_min_separation_m;
    const size_t clusters = objects.size();
    for (size_t j = 0; j < clusters; ++j) {
      if (objects[j].cells < 2) continue;
      std::vector<int> inside;
      for (int i = 0; i < static_cast<int>(predicted.size()); ++i) {
        if (StillObject(previous_[i])) continue;
        const Eigen::Vector2d& p = predicted[i];
        if ((p.array() < objects[j].min.array() - margin).any() ||
            (p.array() > objects[j].max.array() + margin).any())
          continue;
        bool apart = true;
        for (int k : inside) apart = apart && (predicted[k] - p).squaredNorm() >= sep2;
        if (apart) inside.push_back(i);
      }
      if (inside.size() < 2) continue;
      std::vector<MovingObject> parts(inside.size());
      std::vector<SightExtent> part_sight(inside.size());
      std::vector<int> part_of(m, -1);
      for (int c = 0; c < m; ++c) {
        if (cell_object[c] != static_cast<int>(j)) continue;
        const Eigen::Vector2d p = grid.CellCenter(cells[c]);
        size_t best = 0;
        for (size_t k = 1; k < inside.size(); ++k)
          if ((p - predicted[inside[k]]).squaredNorm() < (p - predicted[inside[best]]).squaredNorm()) best = k;
        AddCell(parts[best], p);
        if (shape_test) part_sight[best].Add(p - *laser);
        part_of[c] = static_cast<int>(best);
      }
      std::vector<int> index(parts.size(), -1);
      for (size_t k = 0; k < parts.size(); ++k) {
        if (parts[k].cells == 0) continue;
        const bool first = std::all_of(index.begin(), index.end(), [](int v) { return v < 0; });
        index[k] = first ? static_cast<int>(j) : static_cast<int>(objects.size());
        if (first) {
          objects[j] = parts[k];
          sight[j] = part_sight[k];
        } else {
          objects.push_back(parts[k]);
          sight.push_back(part_sight[k]);
        }
      }
      for (int c = 0; c < m; ++c)
        if (part_of[c] >= 0) cell_object[c] = index[part_of[c]];
      ++out.split;
    }
  }
  // Hysteresis: Eq. 3 sees only part of a walker in some scans (cells uncovered in its own
  // shadow, a leg moving along the line of sight), leaving a cluster under min_cells. Such a
  // cluster continues an object of the previous scan when it lies within the gate.
  const double gate2 = options_.track_gate_m * options_.track_gate_m;
  // A lost object's prediction is less certain: its gates grow by lost_gate_growth_m per
  // scan lost.
  const auto grown = [&](int i, double r) { return r + previous_[i].lost * options_.lost_gate_growth_m; };
  const auto nearest_previous = [&](const Eigen::Vector2d& p, double max2) {
    int best = -1;
    double best2 = std::numeric_limits<double>::infinity();
    const double r = std::sqrt(max2);
    for (int i = 0; i < static_cast<int>(predicted.size()); ++i) {
      const double d2 = (p - predicted[i]).squaredNorm(), g = grown(i, r);
      if (d2 <= g * g && d2 < best2) best = i, best2 = d2;
    }
    return best;
  };
  // With gate_counts_as_continued, a kept cluster is weak evidence like a continued object:
  // it counts towards continue_max_scans, so that a chain of weak evidence (noise next to a
  // continued object) ends; only a cluster of min_cells starts the count again.
  const bool weak_counts = options_.continue_gate_m > 0 && options_.gate_counts_as_continued;
  std::vector<char> grazing(objects.size(), 0);
  // Support: an object of fewer moving cells than min_support_cells is reported only when at
  // least that many of the latest scan's hit cells, not static, lie within cluster_distance_m
  // of its extent (the person is seen by that many returns, not only its moving ones); else
  // it is remembered unreported (see lost_max_scans).
  std::vector<MovingObject> hidden;
  const auto supported = [&](const MovingObject& o) {
    if (o.cells >= options_.min_support_cells) return true;
    const Eigen::Vector2d lo = (o.min.array() - options_.cluster_distance_m).matrix();
    const Eigen::Vector2d hi = (o.max.array() + options_.cluster_distance_m).matrix();
    const CellIndex a = grid.WorldToCell(lo), b = grid.WorldToCell(hi);
    int support = 0;
    for (size_t h = 0; h < grid.HitCells().size(); ++h) {
      const CellIndex& c = grid.HitCells()[h];
      if (grazing_hit_[h] || c.x < a.x || c.x > b.x || c.y < a.y || c.y > b.y || is_static(c)) continue;
      if (++support >= options_.min_support_cells) return true;
    }
    return false;
  };
  const int blob_r = static_cast<int>(std::lround(options_.blob_static_radius_m / grid.options().resolution_m));
  // Blobs: which objects have a return of a blob of the scan in every cell.
  std::vector<char> on_blobs(objects.size(), !blob_cells_.empty());
  if (!blob_cells_.empty())
    for (int i = 0; i < m; ++i)
      if (!std::binary_search(blob_cells_.begin(), blob_cells_.end(), CellKey(cells[i])) ||
          near_static_within(cells[i], blob_r))
        on_blobs[cell_object[i]] = 0;
  std::vector<std::pair<Eigen::Vector2d, int>> blob_chains;
  for (size_t j = 0; j < objects.size(); ++j) {
    MovingObject& o = objects[j];
    o.centroid /= o.cells;
    if (shape_test && Grazing(sight[j], options_)) {
      grazing[j] = 1;
      ++out.rejected_grazing;
      continue;
    }
    if (o.cells < options_.min_cells) {
      const int i = gate2 > 0 && o.cells >= options_.track_min_cells ? nearest_previous(o.centroid, gate2) : -1;
      // gate_needs_step: like continuation, the gate only keeps a moving object going.
      const bool moving = i < 0 || !options_.gate_needs_step || !StillObject(previous_[i]);
      if (i >= 0 && moving && (!weak_counts || previous_[i].coasted < options_.continue_max_scans)) {
        if (weak_counts) o.coasted = previous_[i].coasted + 1;
        // (A blob near a previous object needs support like any gated cluster: reporting
        // it on its own returns cost the loop's and the crowded scenario's precision.)
        if (!supported(o)) {
          ++out.unsupported;
          hidden.push_back(o);
          continue;
        }
        ++out.kept_by_gate;
      } else if (on_blobs[j] && laser != nullptr && o.cells >= options_.blob_min_cells &&
                 (o.centroid - *laser).norm() >= options_.blob_min_range_m &&
                 ChainBlob(o.centroid, gate2, &blob_chains) >= options_.blob_confirm_scans) {
        ++out.kept_as_blob;
      } else {
        ++out.dropped_small;
        continue;
      }
    }
    o.id = static_cast<int>(out.objects.size());
    out.objects.push_back(o);
  }
  blob_chains_ = std::move(blob_chains);
  if (out.rejected_grazing > 0) {
    // The cells of a grazing surface are not moving cells either.
    std::vector<CellIndex> kept;
    for (int i = 0; i < m; ++i)
      if (!grazing[cell_object[i]]) kept.push_back(cells[i]);
    out.moving_cells = std::move(kept);
  }

  // Track-before-detect continuation: a previous object that no cluster continues takes
  // the hit cells near its predicted position that pass the static-neighbour filter but not
  // Eq. 3 (a walker turning or pausing is hit again where it was; one receding along the
  // line of sight uncovers cells that were in its own shadow, never seen free).
  const double cgate = options_.continue_gate_m;
  const double own2 = std::max(gate2, cgate * cgate);
  // Every previous object near a reported one is continued by it (a walker reported as two
  // leg objects in the last scan and as one now must not get a second, continued object).
  const auto near_reported = [&](const Eigen::Vector2d& p) {
    for (const MovingObject& o : out.objects)
      if ((o.centroid - p).squaredNorm() <= own2) return true;
    for (const MovingObject& o : hidden)
      if ((o.centroid - p).squaredNorm() <= own2) return true;
    return false;
  };
  if (cgate > 0 && !previous_.empty()) {
    const auto& hits = grid.HitCells();
    used_.assign(grazing_hit_.begin(), grazing_hit_.end());  // grazing cells never continue an object
    // Eq. 3 cells never qualify below (they were clustered above); continued objects take
    // their cells so that two gates never share one.
    for (int i = 0; i < static_cast<int>(previous_.size()); ++i) {
      if (previous_[i].coasted >= options_.continue_max_scans || near_reported(predicted[i])) continue;
      // Only a moving object is continued: weak evidence on a stationary spot is what a
      // ghost on structure looks like (a walker that stops is static by Eq. 3 anyway).
      if (StillObject(previous_[i])) continue;
      const CellIndex pc = grid.WorldToCell(predicted[i]);
      const double cg_cells = grown(i, cgate) / grid.options().resolution_m;
      const double cg2_cells = cg_cells * cg_cells;
      MovingObject o;
      SightExtent extent;
      std::vector<int> taken;
      for (int h = 0; h < static_cast<int>(hits.size()); ++h) {
        if (used_[h]) continue;
        const CellIndex c = hits[h];
        const double dx = c.x - pc.x, dy = c.y - pc.y;
        if (dx * dx + dy * dy > cg2_cells) continue;
        if (!grid.Occupied(c) || IsMoving(grid, c, n)) continue;  // Eq. 3 cells were clustered above
        if (!grid.FreeCountExceeds(c, options_.continue_min_free - 1)) continue;
        if (is_static(c) || near_static(c)) continue;
        const Eigen::Vector2d p = grid.CellCenter(c);
        if (shape_test) extent.Add(p - *laser);
        AddCell(o, p);
        taken.push_back(h);
      }
      if (o.cells < options_.track_min_cells || o.cells == 0) continue;
      o.centroid /= o.cells;
      if (near_reported(o.centroid)) continue;  // the cells belong to an object reported already
      if (shape_test && Grazing(extent, options_)) {
        ++out.rejected_grazing;
        continue;
      }
      for (int h : taken) used_[h] = 1;
      o.coasted = previous_[i].coasted + 1;
      if (!supported(o)) {
        ++out.unsupported;
        hidden.push_back(o);
        continue;
      }
      o.id = static_cast<int>(out.objects.size());
      out.objects.push_back(o);
      ++out.continued;
    }
  }

  // The objects' state for the next scan: each takes the velocity of the nearest previous
  // object (the mean of its old velocity and the new step, at most max_step_m).
  std::vector<Previous> next;
  const double assoc2 = std::max(gate2, cgate * cgate);
  const size_t reported = out.objects.size();
  for (size_t j = 0; j < reported + hidden.size(); ++j) {
    const MovingObject& o = j < reported ? out.objects[j] : hidden[j - reported];
    Previous q;
    q.centroid = q.observed = o.centroid;
    q.coasted = o.coasted;
    const int i = assoc2 > 0 && options_.predict_velocity ? nearest_previous(q.centroid, assoc2) : -1;
    // Seen but not reported: remembered (observed, so not lost) only with lost_max_scans.
    if (j >= reported && options_.lost_max_scans == 0) continue;
    if (i >= 0) {
      // The first step is the velocity; later steps are averaged with it.
      // (A lost object's step: the mean per scan since it was last seen, not the jump from
      // its prediction.)
      const Eigen::Vector2d step = (q.centroid - previous_[i].observed) / (previous_[i].lost + 1);
      Eigen::Vector2d v = previous_[i].age == 0 ? step : Eigen::Vector2d(0.5 * (previous_[i].velocity + step));
      q.age = previous_[i].age + 1;
      const double norm = v.norm();
      if (norm > options_.max_step_m) v *= options_.max_step_m / norm;
      q.velocity = v;
    }
    next.push_back(q);
  }
  // Lost objects: a moving object that nothing took up (no cluster near it, no continuation)
  // is remembered on its prediction, unreported, so that it can be taken up again.
  if (options_.lost_max_scans > 0) {
    for (size_t i = 0; i < previous_.size(); ++i) {
      const Previous& p = previous_[i];
      if (p.lost >= options_.lost_max_scans || StillObject(p) || near_reported(predicted[i])) continue;
      Previous q = p;
      q.centroid = predicted[i];
      ++q.lost;
      next.push_back(q);
      ++out.lost;
    }
  }
  previous_ = std::move(next);
  return out;
}

}  // namespace lookout::grid
