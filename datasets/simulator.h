// Laser scans of a Scenario (datasets/scenario.h) as a Hokuyo UTM-30LX would record them,
// with ground truth. Deterministic from (options, seed).
//
// The sensor model: `beams` rays evenly over `fov_deg` centred on the laser's x axis,
// `rate_hz` scans a second, returns between min_range_m and max_range_m with Gaussian
// range noise; each beam drops out (invalid reading, 0.0 in the log) with probability
// dropout; beyond max range there is no return (the log carries max_range). Rays hit the
// world's polygon edges and the pedestrians' leg discs (nearest first).
// Odometry noise (optional) perturbs each step's motion in proportion to its length and
// turn; the scans then carry the drifting odometry pose and the ground truth is given in
// that same odometry frame, so that the grid and the truth agree at every scan.
#pragma once

#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

#include "datasets/scenario.h"
#include "common/laser_scan.h"

namespace lookout::datasets {

struct LaserModel {
  int beams = 1081;
  double fov_deg = 270.0;
  double rate_hz = 40.0;
  double min_range_m = 0.1;
  double max_range_m = 30.0;
  double range_noise_m = 0.01;  // standard deviation
  double dropout = 0.005;       // probability of an invalid reading per beam
};

struct SimulatorOptions {
  ScenarioKind scenario = ScenarioKind::kStatic;
  uint64_t seed = 1;
  double duration_s = 0.0;  // 0: the scenario's own duration
  LaserModel laser;
  double odometry_noise_translation = 0.0;  // std dev of the error per metre driven
  double odometry_noise_rotation = 0.0;     // std dev of the error per radian turned
  int min_visible_beams = 3;  // a person is in the ground truth when hit by this many beams

  // Throws std::invalid_argument naming the field and value that are wrong.
  void Validate() const;
};

struct GroundTruthPerson {
  int id = 0;
  Eigen::Vector2d odom{0, 0};   // the scan's odometry (global) frame
  Eigen::Vector2d laser{0, 0};  // the laser frame
  double speed_mps = 0.0;
  int beams = 0;  // beams of this scan that hit the person
  Eigen::Vector2d legs_odom[2] = {{0, 0}, {0, 0}};  // the leg discs' centres, odometry frame
};

struct SimulatedScan {
  int index = 0;
  LaserScan scan;                 // poses are the (possibly noisy) odometry
  std::vector<GroundTruthPerson> people;  // those hit by >= min_visible_beams beams
};

class Simulator {
 public:
  explicit Simulator(const SimulatorOptions& options);

  const Scenario& scenario() const { return scenario_; }
  int ScanCount() const { return scan_count_; }
  // The next scan; false after the last one.
  bool Next(SimulatedScan* out);

 private:
  double CastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                 const std::vector<PersonState>& people, int* person) const;

  SimulatorOptions options_;
  Scenario scenario_;
  int scan_count_ = 0;
  int next_ = 0;
  std::mt19937_64 rng_;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> edges_;
  Pose2D last_true_, odom_;
};

// Distance along the ray origin + t * dir (dir of unit length) to where it enters the disc,
// t > 0; +infinity when it misses (or starts inside). The leg model of the simulator and
// of walker_injector.h.
double RayDiscDistance(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                       const Eigen::Vector2d& centre, double radius);

// Runs a whole simulation; scans in order.
std::vector<SimulatedScan> Simulate(const SimulatorOptions& options);

}  // namespace lookout::datasets

namespace lookout::datasets {

// Writes the ground truth of `scans` as CSV (atomically), one row per visible person per
// scan: scan_index,stamp,person_id,x_odom,y_odom,x_laser,y_laser,speed_mps,beams.
void WriteGroundTruthCsv(const std::filesystem::path& path, const std::vector<SimulatedScan>& scans);

}  // namespace lookout::datasets
