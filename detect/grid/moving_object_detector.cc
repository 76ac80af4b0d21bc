#include "detect/grid/moving_object_detector.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lookout::grid {
namespace {

[[noreturn]] void Bad(const char* field, double value, const char* want) {
  std::ostringstream s;
  s << "MovingObjectOptions." << field << " = " << value << ": " << want;
  throw std::invalid_argument(s.str());
}

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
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
  if (static_min_occupied < 1 || static_min_occupied > 16)
    Bad("static_min_occupied", static_min_occupied, "must lie in [1, 16] scans");
}

MovingObjectDetector::MovingObjectDetector(const MovingObjectOptions& options)
    : options_(options) {
  options_.Validate();
}

bool MovingObjectDetector::IsMoving(const OccupancyGrid& grid, CellIndex c, int ratio_n) {
  // Eq. 3: sigma_k(i) > N mu_k(i) and OG_k(i) > 0.5 (log-odds > 0).
  if (!grid.Occupied(c)) return false;
  const auto k = grid.CountersAt(c);
  return k.free > ratio_n * k.occupied;
}

MovingDetection MovingObjectDetector::Detect(const OccupancyGrid& grid) {
  MovingDetection out;
  const int n = options_.ratio_n;
  candidates_.assign(grid.HitCells().begin(), grid.HitCells().end());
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
    const auto k = grid.CountersAt(q);
    if (k.free > n * k.occupied) return false;  // Eq. 3-moving
    const bool confident = lq >= q_static && (max_free < 0 || k.free <= max_free);
    const bool persistent = k.occupied >= min_occ;
    switch (rule) {
      case StaticNeighbourRule::kConfident: return confident;
      case StaticNeighbourRule::kPersistent: return persistent;
      case StaticNeighbourRule::kEither: return confident || persistent;
    }
    return false;
  };
  for (const CellIndex& c : candidates_) {
    if (!IsMoving(grid, c, n)) continue;
    ++out.eq3_moving;
    // Static-neighbour filter (SPEC §3): a moving cell touching static structure is
    // most likely noise on that structure.
    bool near_static = false;
    for (int dy = -r; dy <= r && !near_static; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        if (dx == 0 && dy == 0) continue;
        if (is_static({c.x + dx, c.y + dy})) {
          near_static = true;
          break;
        }
      }
    if (near_static) {
      ++out.relabelled_static;
      continue;
    }
    out.moving_cells.push_back(c);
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
        const int ra = Find(parent_, order_[a]), rb = Find(parent_, order_[b]);
        if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
  }
  // Group in order of each cluster's first cell so that ids are deterministic.
  std::vector<int> slot(m, -1);
  std::vector<MovingObject> objects;
  for (int i = 0; i < m; ++i) {
    const int root = Find(parent_, i);
    if (slot[root] < 0) {
      slot[root] = static_cast<int>(objects.size());
      MovingObject o;
      o.min = o.max = grid.CellCenter(cells[i]);
      objects.push_back(o);
    }
    MovingObject& o = objects[slot[root]];
    const Eigen::Vector2d p = grid.CellCenter(cells[i]);
    o.centroid += p;
    o.min = o.min.cwiseMin(p);
    o.max = o.max.cwiseMax(p);
    ++o.cells;
  }
  // Hysteresis: Eq. 3 sees only part of a walker in some scans (cells uncovered in its own
  // shadow, a leg moving along the line of sight), leaving a cluster under min_cells. Such a
  // cluster continues an object of the previous scan when it lies within the gate.
  const double gate2 = options_.track_gate_m * options_.track_gate_m;
  const auto near_previous = [&](const Eigen::Vector2d& p) {
    for (const auto& q : previous_)
      if ((p - q).squaredNorm() <= gate2) return true;
    return false;
  };
  for (MovingObject& o : objects) {
    o.centroid /= o.cells;
    if (o.cells < options_.min_cells) {
      if (gate2 > 0 && o.cells >= options_.track_min_cells && near_previous(o.centroid)) {
        ++out.kept_by_gate;
      } else {
        ++out.dropped_small;
        continue;
      }
    }
    o.id = static_cast<int>(out.objects.size());
    out.objects.push_back(o);
  }
  previous_.clear();
  for (const MovingObject& o : out.objects) previous_.push_back(o.centroid);
  return out;
}

}  // namespace lookout::grid
