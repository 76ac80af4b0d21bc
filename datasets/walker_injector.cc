#include "datasets/walker_injector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/invalid_option.h"

namespace lookout::datasets {
namespace {

using V = Eigen::Vector2d;

[[noreturn]] void Bad(const char* field, double value, const char* want) {
  ThrowInvalidOption("WalkerInjectionOptions", field, value, want);
}

V LeftNormal(const V& d) { return {-d.y(), d.x()}; }

// The laser's path through the log, by arc length. Points closer than 1 cm to the last one
// kept are dropped (a robot turning on the spot has no direction of travel).
class Path {
 public:
  explicit Path(const std::vector<LaserScan>& scans) {
    for (const auto& s : scans) {
      const V p(s.laser_pose.x, s.laser_pose.y);
      if (!points_.empty() && (p - points_.back()).norm() < 0.01) continue;
      arc_.push_back(points_.empty() ? 0.0 : arc_.back() + (p - points_.back()).norm());
      points_.push_back(p);
    }
  }
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }

  V At(double s) const {
    s = std::clamp(s, 0.0, length());
    const size_t j = std::min<size_t>(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin(), arc_.size() - 1);
    if (j == 0) return points_.front();
    const double len = arc_[j] - arc_[j - 1];
    const double u = len > 0 ? (s - arc_[j - 1]) / len : 0.0;
    return points_[j - 1] + u * (points_[j] - points_[j - 1]);
  }
  // The direction of travel over the metre around s: a central difference, so that an
  // offset walker rounds the robot's corners instead of jumping across them.
  V Tangent(double s) const {
    const double a = std::max(0.0, s - 0.5), b = std::min(length(), s + 0.5);
    const V d = At(b) - At(a);
    const double n = d.norm();
    return n > 1e-9 ? V(d / n) : V(1, 0);
  }

 private:
  std::vector<V> points_;
  std::vector<double> arc_;
};

struct Walker {
  double start_arc = 0, direction = 1, speed = 1, offset = 0, wander_phase = 0;
};

struct WalkerPose {
  V body{0, 0};
  V legs[2] = {{0, 0}, {0, 0}};
};

// The walker's body line after walking `walked` metres (back and forth along [0, L] of the
// path, at its wandering offset) and the path's left normal there. The normal does not turn
// with the walker: a walker who turns back keeps each foot on its side of the line, so the
// feet stay put through the turn (they swap sides only as seen by the walker).
void BodyAt(const Walker& w, const Path& path, double walked, const WalkerInjectionOptions& o, V* at, V* normal) {
  const double L = path.length();
  double m = std::fmod(w.start_arc + w.direction * walked, 2 * L);
  if (m < 0) m += 2 * L;
  const double s = m <= L ? m : 2 * L - m;  // along the path, then back
  *normal = LeftNormal(path.Tangent(s));
  const double offset = w.offset + std::copysign(o.wander_m, w.offset) *
                                        std::sin(2 * M_PI * walked / o.wander_wavelength_m + w.wander_phase);
  *at = path.At(s) + offset * *normal;
}

// Where a walker is after walking for `elapsed` seconds. A foot is where the body line was
// when the walker had walked walked + LegOffsetAlong, half the spacing to its side: that
// distance holds still while the foot stands, so the foot stands still on the floor even
// where the line bends or turns back at the path's end.
WalkerPose Locate(const Walker& w, const Path& path, double elapsed, const WalkerInjectionOptions& o) {
  const double walked = w.speed * elapsed;
  WalkerPose p;
  V normal;
  BodyAt(w, path, walked, o, &p.body, &normal);
  for (int k = 0; k < 2; ++k) {
    V foot;
    BodyAt(w, path, walked + LegOffsetAlong(walked, k, o), o, &foot, &normal);
    p.legs[k] = foot + (k == 0 ? 0.5 : -0.5) * o.leg_spacing_m * normal;
  }
  return p;
}

}  // namespace

double LegOffsetAlong(double walked_m, int leg, const WalkerInjectionOptions& o) {
  // In cycles: the foot holds still for sf of each cycle, then swings a whole cycle's
  // travel forward; the mean over a cycle of (foot - body) is -sf / 2 cycles, hence the
  // + sf / 2 that centres the legs on the body. The legs are half a cycle apart.
  const double sf = o.stance_fraction;
  const double u = walked_m / o.gait_cycle_m + 0.5 * leg;
  const double cycle = std::floor(u), f = u - cycle;
  const double foot = cycle + (f < sf ? 0.0 : (f - sf) / (1.0 - sf));
  return o.gait_cycle_m * (foot - u + sf / 2);
}

void WalkerInjectionOptions::Validate() const {
  if (walkers < 0 || walkers > 100) Bad("walkers", walkers, "must lie in [0, 100]");
  if (!(min_speed_mps > 0 && min_speed_mps <= max_speed_mps)) Bad("min_speed_mps", min_speed_mps, "must lie in (0, max_speed_mps]");
  if (!(max_speed_mps <= 5)) Bad("max_speed_mps", max_speed_mps, "must be at most 5");
  if (!(min_offset_m >= 0 && min_offset_m <= max_offset_m)) Bad("min_offset_m", min_offset_m, "must lie in [0, max_offset_m]");
  if (!(max_offset_m <= 10)) Bad("max_offset_m", max_offset_m, "must be at most 10");
  if (!(wander_m >= 0 && wander_m <= min_offset_m)) Bad("wander_m", wander_m, "must lie in [0, min_offset_m] (a walker keeps to its side of the path)");
  if (!(wander_wavelength_m > 0 && wander_wavelength_m <= 1000)) Bad("wander_wavelength_m", wander_wavelength_m, "must lie in (0, 1000]");
  if (!(gait_cycle_m > 0 && gait_cycle_m <= 5)) Bad("gait_cycle_m", gait_cycle_m, "must lie in (0, 5]");
  if (!(stance_fraction > 0 && stance_fraction < 1)) Bad("stance_fraction", stance_fraction, "must lie in (0, 1)");
  if (!(leg_spacing_m >= 0 && leg_spacing_m <= 1)) Bad("leg_spacing_m", leg_spacing_m, "must lie in [0, 1]");
  if (!(leg_radius_m > 0 && leg_radius_m <= 0.5)) Bad("leg_radius_m", leg_radius_m, "must lie in (0, 0.5]");
  if (!(range_noise_m >= 0 && range_noise_m <= 1)) Bad("range_noise_m", range_noise_m, "must lie in [0, 1]");
  if (min_visible_beams < 1) Bad("min_visible_beams", min_visible_beams, "must be >= 1");
}

std::vector<SimulatedScan> InjectWalkers(const std::vector<LaserScan>& scans, const WalkerInjectionOptions& o) {
  o.Validate();
  if (scans.size() < 2) throw std::invalid_argument("InjectWalkers: the log has " + std::to_string(scans.size()) + " scans; at least 2 are needed");
  for (size_t k = 1; k < scans.size(); ++k)
    if (!(scans[k].timestamp > scans[k - 1].timestamp))
      throw std::invalid_argument("InjectWalkers: scan " + std::to_string(k) + ": timestamp " + std::to_string(scans[k].timestamp) +
                                  " does not follow " + std::to_string(scans[k - 1].timestamp) + " (the walkers need the time)");
  const Path path(scans);
  if (path.length() < 1.0)
    throw std::invalid_argument("InjectWalkers: the laser travels " + std::to_string(path.length()) +
                                " m in the log; the walkers walk along its path, which needs at least 1 m");

  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Walker> walkers(o.walkers);
  for (auto& w : walkers) {
    w.start_arc = u01(rng) * path.length();
    w.direction = u01(rng) < 0.5 ? -1.0 : 1.0;
    w.speed = o.min_speed_mps + u01(rng) * (o.max_speed_mps - o.min_speed_mps);
    w.offset = (u01(rng) < 0.5 ? -1.0 : 1.0) * (o.min_offset_m + u01(rng) * (o.max_offset_m - o.min_offset_m));
    w.wander_phase = 2 * M_PI * u01(rng);
  }
  std::normal_distribution<double> noise(0.0, o.range_noise_m);

  std::vector<SimulatedScan> out(scans.size());
  std::vector<WalkerPose> poses(walkers.size());
  for (size_t k = 0; k < scans.size(); ++k) {
    SimulatedScan& s = out[k];
    s.index = static_cast<int>(k);
    s.scan = scans[k];
    LaserScan& scan = s.scan;
    const double elapsed = scan.timestamp - scans.front().timestamp;
    for (size_t w = 0; w < walkers.size(); ++w) poses[w] = Locate(walkers[w], path, elapsed, o);
    const V origin(scan.laser_pose.x, scan.laser_pose.y);
    const double far = scan.max_range > 0 ? scan.max_range : std::numeric_limits<double>::infinity();
    std::vector<int> hits(walkers.size(), 0);
    for (size_t i = 0; i < scan.ranges.size(); ++i) {
      const double a = scan.laser_pose.theta + scan.Angle(i);
      const V dir(std::cos(a), std::sin(a));
      double best = std::numeric_limits<double>::infinity();
      int who = -1;
      for (size_t w = 0; w < poses.size(); ++w)
        for (const V& leg : poses[w].legs) {
          const double t = RayDiscDistance(origin, dir, leg, o.leg_radius_m);
          if (t < best) {
            best = t;
            who = static_cast<int>(w);
          }
        }
      if (who < 0 || best < scan.min_range || best >= far) continue;
      // A leg behind the log's own return is hidden by it.
      if (scan.Kind(i) == BeamKind::kHit && scan.ranges[i] <= best) continue;
      const double r = best + (o.range_noise_m > 0 ? noise(rng) : 0.0);
      scan.ranges[i] = static_cast<float>(std::clamp(r, static_cast<double>(scan.min_range), far - 1e-3));
      ++hits[who];
    }
    for (size_t w = 0; w < walkers.size(); ++w) {
      if (hits[w] < o.min_visible_beams) continue;
      GroundTruthPerson g;
      g.id = static_cast<int>(w) + 1;
      g.odom = poses[w].body;
      g.laser = scan.laser_pose.ToLocal(g.odom);
      g.speed_mps = walkers[w].speed;
      g.beams = hits[w];
      for (int k = 0; k < 2; ++k) g.legs_odom[k] = poses[w].legs[k];
      s.people.push_back(g);
    }
  }
  return out;
}

}  // namespace lookout::datasets
