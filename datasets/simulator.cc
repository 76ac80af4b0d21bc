#include "datasets/simulator.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/invalid_option.h"

namespace lookout::datasets {
namespace {

using V = Eigen::Vector2d;

[[noreturn]] void Bad(const char* field, double value, const char* want) {
  ThrowInvalidOption("SimulatorOptions", field, value, want);
}

double Cross(const V& a, const V& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

void SimulatorOptions::Validate() const {
  if (laser.beams < 2 || laser.beams > 100000) Bad("laser.beams", laser.beams, "must lie in [2, 100000]");
  if (!(laser.fov_deg > 0 && laser.fov_deg <= 360)) Bad("laser.fov_deg", laser.fov_deg, "must lie in (0, 360]");
  if (!(laser.rate_hz > 0 && laser.rate_hz <= 1000)) Bad("laser.rate_hz", laser.rate_hz, "must lie in (0, 1000]");
  if (!(laser.min_range_m >= 0)) Bad("laser.min_range_m", laser.min_range_m, "must be >= 0");
  if (!(laser.max_range_m > laser.min_range_m)) Bad("laser.max_range_m", laser.max_range_m, "must exceed min_range_m");
  if (!(laser.range_noise_m >= 0)) Bad("laser.range_noise_m", laser.range_noise_m, "must be >= 0");
  if (!(laser.dropout >= 0 && laser.dropout < 1)) Bad("laser.dropout", laser.dropout, "must lie in [0, 1)");
  if (!(duration_s >= 0 && duration_s < 1e6)) Bad("duration_s", duration_s, "must lie in [0, 1e6)");
  if (!(odometry_noise_translation >= 0)) Bad("odometry_noise_translation", odometry_noise_translation, "must be >= 0");
  if (!(odometry_noise_rotation >= 0)) Bad("odometry_noise_rotation", odometry_noise_rotation, "must be >= 0");
  if (min_visible_beams < 1) Bad("min_visible_beams", min_visible_beams, "must be >= 1");
}

Simulator::Simulator(const SimulatorOptions& options)
    : options_(options), scenario_(Scenario::Make(options.scenario, options.seed)), rng_(options.seed) {
  options_.Validate();
  const double duration = options_.duration_s > 0 ? options_.duration_s : scenario_.duration_s();
  scan_count_ = static_cast<int>(std::floor(duration * options_.laser.rate_hz));
  for (const auto& poly : scenario_.World())
    for (size_t i = 0; i < poly.vertices.size(); ++i)
      edges_.push_back({poly.vertices[i], poly.vertices[(i + 1) % poly.vertices.size()]});
  last_true_ = odom_ = scenario_.RobotPoseAt(0.0);
}

double RayDiscDistance(const V& origin, const V& dir, const V& centre, double radius) {
  const V w = origin - centre;
  const double b = w.dot(dir);
  const double c = w.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t > 0 ? t : std::numeric_limits<double>::infinity();
}

double Simulator::CastRay(const V& o, const V& d, const std::vector<PersonState>& people,
                          int* person) const {
  double best = std::numeric_limits<double>::infinity();
  *person = -1;
  for (const auto& [a, b] : edges_) {
    // o + t d = a + u (b - a), t > 0, u in [0, 1].
    const V e = b - a;
    const double den = Cross(d, e);
    if (std::abs(den) < 1e-12) continue;
    const V w = a - o;
    const double t = Cross(w, e) / den;
    const double u = Cross(w, d) / den;
    if (t > 0 && u >= 0 && u <= 1 && t < best) best = t;
  }
  for (size_t i = 0; i < people.size(); ++i)
    for (const V& leg : people[i].legs) {
      const double t = RayDiscDistance(o, d, leg, people[i].leg_radius);
      if (t < best) {
        best = t;
        *person = static_cast<int>(i);
      }
    }
  return best;
}

bool Simulator::Next(SimulatedScan* out) {
  if (next_ >= scan_count_) return false;
  const auto& L = options_.laser;
  const double t = next_ / L.rate_hz;
  const Pose2D truth = scenario_.RobotPoseAt(t);
  // Odometry: integrate the true step with multiplicative noise (relative motion model).
  {
    const Pose2D step = last_true_.Inverse().Compose(truth);
    const double dist = std::hypot(step.x, step.y), turn = std::abs(step.theta);
    Pose2D noisy = step;
    if (options_.odometry_noise_translation > 0 && dist > 0) {
      std::normal_distribution<double> n(0.0, options_.odometry_noise_translation * dist);
      noisy.x += n(rng_);
      noisy.y += n(rng_);
    }
    if (options_.odometry_noise_rotation > 0 && (turn > 0 || dist > 0)) {
      std::normal_distribution<double> n(0.0, options_.odometry_noise_rotation * (turn + 0.1 * dist));
      noisy.theta += n(rng_);
    }
    odom_ = next_ == 0 ? truth : odom_.Compose(noisy);
    last_true_ = truth;
  }
  const Pose2D laser_true = truth.Compose(scenario_.laser_mount());
  const Pose2D laser_odom = odom_.Compose(scenario_.laser_mount());
  const std::vector<PersonState> people = scenario_.PeopleAt(t);

  SimulatedScan s;
  s.index = next_;
  auto& scan = s.scan;
  scan.timestamp = t;
  const double fov = L.fov_deg * M_PI / 180.0;
  scan.start_angle = -fov / 2;
  scan.angle_increment = fov / (L.beams - 1);
  scan.min_range = static_cast<float>(L.min_range_m);
  scan.max_range = static_cast<float>(L.max_range_m);
  scan.laser_pose = laser_odom;
  scan.robot_pose = odom_;
  scan.ranges.resize(L.beams);
  std::vector<int> hits(people.size(), 0);
  std::normal_distribution<double> noise(0.0, L.range_noise_m);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const V origin(laser_true.x, laser_true.y);
  for (int i = 0; i < L.beams; ++i) {
    const double a = laser_true.theta + scan.Angle(i);
    int person = -1;
    double r = CastRay(origin, V(std::cos(a), std::sin(a)), people, &person);
    // Draw both numbers for every beam so that the stream does not depend on the world.
    const double n = L.range_noise_m > 0 ? noise(rng_) : 0.0;
    const bool drop = u01(rng_) < L.dropout;
    if (r > L.max_range_m) {
      scan.ranges[i] = static_cast<float>(L.max_range_m);  // no return
      continue;
    }
    if (person >= 0) ++hits[person];
    r += n;
    if (drop || r < L.min_range_m) {
      scan.ranges[i] = 0.0f;  // invalid
      continue;
    }
    scan.ranges[i] = static_cast<float>(std::min(r, L.max_range_m - 1e-3));
  }
  for (size_t p = 0; p < people.size(); ++p) {
    if (hits[p] < options_.min_visible_beams) continue;
    GroundTruthPerson g;
    g.id = people[p].id;
    g.laser = laser_true.ToLocal(people[p].position);
    g.odom = laser_odom.ToParent(g.laser);
    g.speed_mps = people[p].velocity.norm();
    g.beams = hits[p];
    for (int k = 0; k < 2; ++k) g.legs_odom[k] = laser_odom.ToParent(laser_true.ToLocal(people[p].legs[k]));
    s.people.push_back(g);
  }
  *out = std::move(s);
  ++next_;
  return true;
}

std::vector<SimulatedScan> Simulate(const SimulatorOptions& options) {
  Simulator sim(options);
  std::vector<SimulatedScan> out;
  out.reserve(sim.ScanCount());
  SimulatedScan s;
  while (sim.Next(&s)) out.push_back(std::move(s));
  return out;
}

}  // namespace lookout::datasets

namespace lookout::datasets {

void WriteGroundTruthCsv(const std::filesystem::path& path, const std::vector<SimulatedScan>& scans) {
  std::string text = "scan_index,stamp,person_id,x_odom,y_odom,x_laser,y_laser,speed_mps,beams\n";
  char buf[256];
  for (const auto& s : scans)
    for (const auto& p : s.people) {
      std::snprintf(buf, sizeof buf, "%d,%.6f,%d,%.4f,%.4f,%.4f,%.4f,%.3f,%d\n", s.index, s.scan.timestamp,
                    p.id, p.odom.x(), p.odom.y(), p.laser.x(), p.laser.y(), p.speed_mps, p.beams);
      text += buf;
    }
  WriteFileAtomically(path, text);
}

}  // namespace lookout::datasets
