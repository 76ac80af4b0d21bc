#include "detect/pointing/walker_memory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <set>
#include <string>

namespace lookout::pointing {
namespace {

[[noreturn]] void Bad(const std::string& field, double v, const std::string& why) {
  throw std::invalid_argument("walker memory: " + field + " = " + std::to_string(v) + " " + why);
}

double Bearing(const Pose2D& robot, const Eigen::Vector2d& global) {
  const Eigen::Vector2d l = GlobalToRobot(robot, global);
  return std::atan2(l.y(), l.x());
}

}  // namespace

void WalkerMemoryOptions::Validate() const {
  if (!(hold_s >= 0)) Bad("hold_s", hold_s, "must be >= 0");
  if (!(reappear_grace_s >= 0)) Bad("reappear_grace_s", reappear_grace_s, "must be >= 0");
  if (!(edge_margin_rad >= 0)) Bad("edge_margin_rad", edge_margin_rad, "must be >= 0");
  if (!(match_gate_m > 0)) Bad("match_gate_m", match_gate_m, "must be > 0");
  if (!(match_gate_growth_mps >= 0))
    Bad("match_gate_growth_mps", match_gate_growth_mps, "must be >= 0");
  if (!(body_half_width_m >= 0)) Bad("body_half_width_m", body_half_width_m, "must be >= 0");
  if (!(laser_fov_rad > 0 && laser_fov_rad <= 2 * M_PI))
    Bad("laser_fov_rad", laser_fov_rad, "must be in (0, 2 pi]");
}

grid::Track RememberedWalker::AsTrack(double t) const {
  grid::Track tr;
  tr.id = id;
  tr.position = At(t);
  tr.velocity = velocity;
  tr.last_update = t;
  tr.last_measurement = lost_t;
  tr.confirmed = true;
  return tr;
}

WalkerMemory::WalkerMemory(const WalkerMemoryOptions& options) : options_(options) {
  options_.Validate();
}

bool WalkerMemory::InLaserView(const Pose2D& robot, const Eigen::Vector2d& global) const {
  const Eigen::Vector2d l = GlobalToRobot(robot, global);
  const double margin = std::atan2(options_.body_half_width_m, std::max(l.norm(), 1e-6));
  return std::abs(std::atan2(l.y(), l.x())) < options_.laser_fov_rad / 2 - margin;
}

void WalkerMemory::Update(double t, const Pose2D& robot, const std::vector<grid::Track>& tracks,
                          const std::map<int, Eigen::Vector2d>& walkers) {
  int newest = 0;
  std::set<int> measured;
  for (const grid::Track& tr : tracks) {
    newest = std::max(newest, tr.id);
    if (tr.measured) measured.insert(tr.id);
  }
  for (const grid::Track& tr : tracks) {
    const auto w = walkers.find(tr.id);
    if (!tr.measured || w == walkers.end()) continue;
    walkers_[tr.id] = {t, tr.position, w->second, Bearing(robot, tr.position)};
  }
  // A walker's track bridged the gap itself: nothing to remember.
  std::erase_if(entries_, [&](const RememberedWalker& e) { return measured.count(e.id) > 0; });
  // Walkers no longer measured: remembered when lost at (or beyond) the view's edge. The
  // tracker's own coasting covers the gaps in the middle of the view.
  for (auto it = walkers_.begin(); it != walkers_.end();) {
    if (measured.count(it->first)) {
      ++it;
      continue;
    }
    const Seen& s = it->second;
    if (std::abs(s.bearing) >= options_.laser_fov_rad / 2 - options_.edge_margin_rad) {
      RememberedWalker e;
      e.id = it->first;
      e.lost_t = s.t;
      e.position = s.position;
      e.velocity = s.velocity;
      e.newest_track_id = newest;
      entries_.push_back(e);
    }
    it = walkers_.erase(it);
  }
  // Hand-over to a track born after the loss, near the prediction (nearest entry first
  // for each track: greedy, as the tracker associates).
  for (const grid::Track& tr : tracks) {
    if (!tr.measured || !tr.confirmed) continue;
    auto best = entries_.end();
    double best_d = 0;
    for (auto e = entries_.begin(); e != entries_.end(); ++e) {
      if (tr.id <= e->newest_track_id) continue;
      const double gate = options_.match_gate_m + options_.match_gate_growth_mps * (t - e->lost_t);
      const double d = (tr.position - e->At(t)).norm();
      if (d < gate && (best == entries_.end() || d < best_d)) {
        best = e;
        best_d = d;
      }
    }
    if (best != entries_.end()) {
      adopted_.insert(tr.id);
      entries_.erase(best);
    }
  }
  // Forget old entries and predictions the laser should have confirmed by now.
  std::erase_if(entries_, [&](RememberedWalker& e) {
    if (t - e.lost_t > options_.hold_s) return true;
    if (InLaserView(robot, e.At(t))) {
      if (e.in_view_since < 0) e.in_view_since = t;
      return t - e.in_view_since > options_.reappear_grace_s;
    }
    e.in_view_since = -1;
    return false;
  });
  std::erase_if(adopted_, [&](int id) {
    return std::none_of(tracks.begin(), tracks.end(), [&](const grid::Track& tr) { return tr.id == id; });
  });
}

}  // namespace lookout::pointing
