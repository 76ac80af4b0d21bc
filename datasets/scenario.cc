#include "datasets/scenario.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace lookout::datasets {
namespace {

using V = Eigen::Vector2d;

WorldPolygon Box(double cx, double cy, double w, double h) {
  return {"box", {V(cx - w / 2, cy - h / 2), V(cx + w / 2, cy - h / 2), V(cx + w / 2, cy + h / 2),
                  V(cx - w / 2, cy + h / 2)}};
}

// A business-jet outline seen from above, nose along +y at (x, nose_y), scaled: at
// scale 1 the fuselage is 16 m, the wing span 14 m, the tail plane 5 m (long straight
// edges at many angles for the grid, and a recognisable silhouette in the renders).
WorldPolygon Aircraft(double axis_x, double nose_y, double scale) {
  const std::vector<V> outline = {
      V(0, 0), V(1.0, -1.5), V(1.0, -6.0), V(7.0, -8.0), V(7.0, -9.5), V(1.0, -8.5), V(1.0, -13.5),
      V(2.5, -15.0), V(2.5, -16.0), V(-2.5, -16.0), V(-2.5, -15.0), V(-1.0, -13.5), V(-1.0, -8.5),
      V(-7.0, -9.5), V(-7.0, -8.0), V(-1.0, -6.0), V(-1.0, -1.5)};
  WorldPolygon p{"aircraft", {}};
  for (const V& q : outline) p.vertices.push_back(V(axis_x + scale * q.x(), nose_y + scale * q.y()));
  return p;
}

WorldPolygon Wall(double x0, double y0, double x1, double y1) { return {"wall", {V(x0, y0), V(x1, y0), V(x1, y1), V(x0, y1)}}; }

// A hangar 36 m x 28 m (x in [-12, 24], y in [-16, 12]) with walls 0.3 m thick.
std::vector<WorldPolygon> Hangar() {
  std::vector<WorldPolygon> w;
  w.push_back(Wall(-12.3, -16.3, 24.3, -16));
  w.push_back(Wall(24, -16, 24.3, 12.3));
  w.push_back(Wall(-12.3, 12, 24, 12.3));
  w.push_back(Wall(-12.3, -16, -12, 12));
  w.push_back(Aircraft(-6.0, 9.0, 0.75));
  w.push_back(Box(16.0, -4.0, 1.0, 1.0));
  w.push_back(Box(18.0, 7.0, 2.0, 1.0));
  w.push_back(Box(5.0, -13.0, 1.5, 1.5));
  w.push_back(Box(-9.0, -10.0, 1.0, 2.0));
  w.push_back(Box(20.0, 2.0, 1.2, 0.8));
  return w;
}

}  // namespace

ScenarioKind ParseScenarioKind(const std::string& name) {
  if (name == "static") return ScenarioKind::kStatic;
  if (name == "moving") return ScenarioKind::kMoving;
  if (name == "crowded") return ScenarioKind::kCrowded;
  if (name == "loop") return ScenarioKind::kLoop;
  throw std::invalid_argument("scenario '" + name + "': expected static, moving, crowded or loop");
}

std::string ScenarioName(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kStatic: return "static";
    case ScenarioKind::kMoving: return "moving";
    case ScenarioKind::kCrowded: return "crowded";
    case ScenarioKind::kLoop: return "loop";
  }
  return "?";
}

namespace {

// A rounded corner at a waypoint: the arc from `entry` (on the incoming leg) to the exit
// point (on the outgoing leg), tangent to both.
struct Corner {
  double tangent = 0;  // distance from the waypoint to the entry and exit points
  double radius = 0;   // 0: sharp
  double turn = 0;     // signed deflection, rad (> 0 left)
};

double Heading(const V& d) { return std::atan2(d.y(), d.x()); }
V Direction(double a) { return V(std::cos(a), std::sin(a)); }

}  // namespace

void WaypointLoop::At(double t, Eigen::Vector2d* position, Eigen::Vector2d* velocity) const {
  *velocity = V::Zero();
  if (waypoints.size() < 2 || speed_mps <= 0.0) {
    *position = waypoints.empty() ? V::Zero() : waypoints[0];
    return;
  }
  const size_t n = waypoints.size();
  // Legs i: waypoints[i] -> waypoints[i + 1]; corner i at waypoints[i] joins leg i - 1 to leg i.
  std::vector<double> len(n);
  std::vector<V> dir(n);
  for (size_t i = 0; i < n; ++i) {
    const V e = waypoints[(i + 1) % n] - waypoints[i];
    len[i] = e.norm();
    dir[i] = len[i] > 0 ? V(e / len[i]) : V::Zero();
  }
  std::vector<Corner> corner(n);
  if (turn_radius_m > 0) {
    for (size_t i = 0; i < n; ++i) {
      const size_t in = (i + n - 1) % n;
      if (len[in] == 0 || len[i] == 0) continue;
      const double turn = std::remainder(Heading(dir[i]) - Heading(dir[in]), 2 * M_PI);
      // A reversal has no tangent arc of finite size: it stays sharp (not used by the
      // scenarios' robot paths).
      if (std::abs(turn) < 1e-9 || std::abs(turn) > M_PI * (179.9 / 180)) continue;
      const double k = std::tan(std::abs(turn) / 2);
      Corner& c = corner[i];
      c.tangent = std::min({turn_radius_m * k, len[in] / 2, len[i] / 2});
      c.radius = c.tangent / k;
      c.turn = turn;
    }
  }
  // Pieces from the exit of corner 0: leg 0's straight part, the arc of corner 1, leg 1, ...
  double perimeter = 0.0;
  for (size_t i = 0; i < n; ++i)
    perimeter += len[i] - corner[i].tangent - corner[(i + 1) % n].tangent +
                 corner[(i + 1) % n].radius * std::abs(corner[(i + 1) % n].turn);
  double s = std::fmod(std::max(0.0, t) * speed_mps, perimeter);
  for (size_t i = 0; i < n; ++i) {
    const Corner& next = corner[(i + 1) % n];
    const double straight = len[i] - corner[i].tangent - next.tangent;
    const double arc = next.radius * std::abs(next.turn);
    if (s <= straight || (i + 1 == n && arc == 0)) {
      *position = waypoints[i] + dir[i] * (corner[i].tangent + std::min(s, straight));
      *velocity = dir[i] * speed_mps;
      return;
    }
    s -= straight;
    if (s <= arc || i + 1 == n) {
      // Tangent direction a = a_in + sign * psi; the centre lies `radius` to the turning
      // side of every point of the arc: p = centre - sign * radius * left_normal(a).
      const double sign = next.turn > 0 ? 1.0 : -1.0;
      const double a_in = Heading(dir[i]);
      const V entry = waypoints[(i + 1) % n] - dir[i] * next.tangent;
      const V centre = entry + sign * next.radius * V(-dir[i].y(), dir[i].x());
      const double a = a_in + sign * std::min(s, arc) / next.radius;
      const V d = Direction(a);
      *position = centre - sign * next.radius * V(-d.y(), d.x());
      *velocity = d * speed_mps;
      return;
    }
    s -= arc;
  }
}

Scenario Scenario::Make(ScenarioKind kind, uint64_t seed) {
  Scenario sc;
  sc.kind_ = kind;
  sc.world_ = Hangar();
  switch (kind) {
    case ScenarioKind::kStatic:
      // Experiment 1: A starts near (5 m) and walks away, B starts far (9.5 m) and
      // comes closer; their order of distance swaps twice per loop. The paths cross the
      // line of sight: a walker receding straight along it cannot be found by Eq. 3
      // (the cells it uncovers were in its own shadow), see docs/GRID.md.
      sc.duration_s_ = 30.0;
      sc.walkers_ = {{{V(3.0, -4.0), V(8.0, 4.0)}, 1.2}, {{V(9.0, -3.0), V(4.0, 3.0)}, 1.0}};
      sc.robot_path_ = {{V(0, 0)}, 0.0};
      break;
    case ScenarioKind::kMoving:
      // Experiment 2, "similar to the first except that the robot and the pedestrians are
      // moving": the robot drives straight ahead (+x along y = -8, the hangar's clear
      // south half) at 0.3 m/s, and two pedestrians zigzag ahead of it as in experiment 1,
      // A from 3 m to 11 m ahead and back, B from 9.5 m to 6.5 m, each turning point placed
      // where the robot will be when the walker reaches it, so that their order of distance
      // swaps four times in 30 s as in experiment 1. The robot's first corner (x = 22) lies
      // beyond the 30 s; the loops close after it.
      sc.duration_s_ = 30.0;
      sc.robot_path_ = {{V(0, -8), V(22, -8), V(22, -10), V(0, -10)}, 0.3, 0.6};
      sc.walkers_ = {{{V(3.5, -11), V(11, -5), V(7.5, -11), V(15, -5), V(12, -11), V(19, -5)}, 1.2},
                     {{V(9.5, -10.5), V(6.5, -5.5), V(14, -10.5), V(11, -5.5), V(18.5, -10.5), V(15.5, -5.5)}, 1.0}};
      break;
    case ScenarioKind::kLoop:
      // Beyond the paper: the robot drives a loop while three people walk around it,
      // into and out of the laser's blind sector behind it as it turns.
      sc.duration_s_ = 40.0;
      // Corners on arcs at 45 deg/s (radius 0.6 / 0.785 = 0.76 m, 2 s per 90-degree
      // corner, centripetal acceleration 0.47 m/s^2): a small inspection robot carrying a
      // PTU and a camera turns at a few tens of degrees a second (differential-drive bases
      // of its size are limited to ~100-300 deg/s, and are driven well below that with a
      // payload on a mast so as not to tip it or blur the images). Earlier the heading
      // jumped 90 degrees between two scans, docs/notes/pointing_corners.md.
      sc.robot_path_ = {{V(0, 0), V(10, 0), V(10, -8), V(0, -8)}, 0.6, 0.6 / kRobotYawRateRadS};
      sc.walkers_ = {{{V(4, 3), V(13, 2), V(12, -10), V(3, -11)}, 1.3},
                     {{V(14, -5), V(6, -4), V(2, 2)}, 0.9},
                     {{V(-3, -12), V(-2, -2), V(6, -3)}, 1.6}};
      break;
    case ScenarioKind::kCrowded: {
      sc.duration_s_ = 30.0;
      sc.robot_path_ = {{V(0, 0)}, 0.0};
      std::mt19937_64 rng(seed);
      std::uniform_real_distribution<double> ux(2.0, 14.0), uy(-6.0, 5.0), us(0.5, 2.0);
      for (int p = 0; p < 12; ++p) {
        WaypointLoop loop;
        for (int k = 0; k < 4; ++k) loop.waypoints.push_back(V(ux(rng), uy(rng)));
        loop.speed_mps = us(rng);
        sc.walkers_.push_back(loop);
      }
      break;
    }
  }
  // Leg radii from the seed, 0.05-0.07 m.
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> ur(0.05, 0.07);
  for (size_t i = 0; i < sc.walkers_.size(); ++i) sc.radii_.push_back(ur(rng));
  return sc;
}

std::vector<PersonState> Scenario::PeopleAt(double t) const {
  std::vector<PersonState> out;
  for (size_t i = 0; i < walkers_.size(); ++i) {
    PersonState p;
    p.id = static_cast<int>(i);
    walkers_[i].At(t, &p.position, &p.velocity);
    p.leg_radius = radii_[i];
    // Legs 0.2 m apart across the direction of travel (or of the last leg of the loop).
    V dir = p.velocity.squaredNorm() > 0 ? V(p.velocity.normalized()) : V(1, 0);
    const V side(-dir.y(), dir.x());
    p.legs[0] = p.position + 0.1 * side;
    p.legs[1] = p.position - 0.1 * side;
    out.push_back(p);
  }
  return out;
}

Pose2D Scenario::RobotPoseAt(double t) const {
  V p, v;
  robot_path_.At(t, &p, &v);
  const double heading = v.squaredNorm() > 0 ? std::atan2(v.y(), v.x()) : parked_heading_;
  return {p.x(), p.y(), heading};
}

}  // namespace lookout::datasets
