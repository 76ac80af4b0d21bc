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
  throw std::invalid_argument("scenario '" + name + "': expected static, moving or crowded");
}

std::string ScenarioName(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kStatic: return "static";
    case ScenarioKind::kMoving: return "moving";
    case ScenarioKind::kCrowded: return "crowded";
  }
  return "?";
}

void WaypointLoop::At(double t, Eigen::Vector2d* position, Eigen::Vector2d* velocity) const {
  *velocity = V::Zero();
  if (waypoints.size() < 2 || speed_mps <= 0.0) {
    *position = waypoints.empty() ? V::Zero() : waypoints[0];
    return;
  }
  double perimeter = 0.0;
  for (size_t i = 0; i < waypoints.size(); ++i)
    perimeter += (waypoints[(i + 1) % waypoints.size()] - waypoints[i]).norm();
  double s = std::fmod(std::max(0.0, t) * speed_mps, perimeter);
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const V a = waypoints[i], b = waypoints[(i + 1) % waypoints.size()];
    const double len = (b - a).norm();
    if (s <= len || i + 1 == waypoints.size()) {
      const V dir = len > 0 ? V((b - a) / len) : V::Zero();
      *position = a + dir * std::min(s, len);
      *velocity = dir * speed_mps;
      return;
    }
    s -= len;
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
      // Experiment 2: the robot drives a loop while three people walk around it.
      sc.duration_s_ = 40.0;
      sc.robot_path_ = {{V(0, 0), V(10, 0), V(10, -8), V(0, -8)}, 0.6};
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

grid::Pose2D Scenario::RobotPoseAt(double t) const {
  V p, v;
  robot_path_.At(t, &p, &v);
  const double heading = v.squaredNorm() > 0 ? std::atan2(v.y(), v.x()) : parked_heading_;
  return {p.x(), p.y(), heading};
}

}  // namespace lookout::datasets
