#include "detect/grid/object_tracker.h"

#include <Eigen/Dense>

#include <algorithm>
#include <stdexcept>

#include "common/invalid_option.h"

namespace lookout::grid {

void ObjectTrackerOptions::Validate() const {
  auto bad = [](const char* field, double v, const char* want) {
    ThrowInvalidOption("ObjectTrackerOptions", field, v, want);
  };
  if (!(gate_m > 0)) bad("gate_m", gate_m, "must be > 0");
  if (!(gate_growth_m_per_s >= 0)) bad("gate_growth_m_per_s", gate_growth_m_per_s, "must be >= 0");
  if (!(accel_noise > 0)) bad("accel_noise", accel_noise, "must be > 0");
  if (!(measurement_noise_m > 0)) bad("measurement_noise_m", measurement_noise_m, "must be > 0");
  if (!(initial_speed_std > 0)) bad("initial_speed_std", initial_speed_std, "must be > 0");
  if (!(max_coast_s >= 0)) bad("max_coast_s", max_coast_s, "must be >= 0");
  if (confirm_hits < 1) bad("confirm_hits", confirm_hits, "must be >= 1");
  if (moving_origin_hit < 1) bad("moving_origin_hit", moving_origin_hit, "must be >= 1");
  if (!(moving_min_displacement_m >= 0)) bad("moving_min_displacement_m", moving_min_displacement_m, "must be >= 0");
  if (!(moving_min_speed_mps >= 0)) bad("moving_min_speed_mps", moving_min_speed_mps, "must be >= 0");
}

ObjectTracker::ObjectTracker(const ObjectTrackerOptions& options) : options_(options) {
  options_.Validate();
}

Track ObjectTracker::Predict(const Track& track, double t, double accel_noise) {
  const double dt = t - track.last_update;
  if (dt <= 0) return track;
  // Constant velocity: F = [I dt*I; 0 I]; Q from white acceleration of std accel_noise.
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  const double q = accel_noise * accel_noise;
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = q * dt4 / 4;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = q * dt3 / 2;
  Q(2, 2) = Q(3, 3) = q * dt2;
  Track p = track;
  p.position = track.position + dt * track.velocity;
  p.covariance = F * track.covariance * F.transpose() + Q;
  p.last_update = t;
  return p;
}

const std::vector<Track>& ObjectTracker::Update(double t,
                                                const std::vector<Eigen::Vector2d>& centroids) {
  if (started_ && t < last_t_) t = last_t_;
  started_ = true;
  last_t_ = t;

  for (Track& tr : tracks_) {
    tr = Predict(tr, t, options_.accel_noise);
    tr.measured = false;
    tr.measurement_index = -1;
  }

  // Greedy global nearest neighbour: all (track, centroid) pairs inside their gate, the
  // closest pair first. Confirmed tracks win ties over tentative ones by a small bias so
  // a clutter blob next to a walker does not steal its measurement.
  struct Pair {
    double cost;
    size_t track, meas;
  };
  std::vector<Pair> pairs;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const double coast = t - tracks_[i].last_measurement;
    const double gate = options_.gate_m + options_.gate_growth_m_per_s * coast;
    for (size_t j = 0; j < centroids.size(); ++j) {
      const double d = (centroids[j] - tracks_[i].position).norm();
      if (d <= gate) pairs.push_back({d - (tracks_[i].confirmed ? 1e-3 : 0.0), i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.cost < b.cost || (a.cost == b.cost && (a.track < b.track ||
                                                    (a.track == b.track && a.meas < b.meas)));
  });
  std::vector<char> meas_used(centroids.size(), 0);
  const double r2 = options_.measurement_noise_m * options_.measurement_noise_m;
  for (const Pair& p : pairs) {
    Track& tr = tracks_[p.track];
    if (tr.measured || meas_used[p.meas]) continue;
    meas_used[p.meas] = 1;
    // Kalman update with H = [I 0], R = r^2 I.
    const Eigen::Matrix<double, 2, 4> H = (Eigen::Matrix<double, 2, 4>() << 1, 0, 0, 0, 0, 1, 0, 0).finished();
    const Eigen::Matrix2d S = H * tr.covariance * H.transpose() + r2 * Eigen::Matrix2d::Identity();
    const Eigen::Matrix<double, 4, 2> K = tr.covariance * H.transpose() * S.inverse();
    Eigen::Vector4d x;
    x << tr.position, tr.velocity;
    x += K * (centroids[p.meas] - tr.position);
    tr.position = x.head<2>();
    tr.velocity = x.tail<2>();
    tr.covariance = (Eigen::Matrix4d::Identity() - K * H) * tr.covariance;
    tr.last_measurement = t;
    tr.measured = true;
    tr.measurement_index = static_cast<int>(p.meas);
    if (++tr.hits >= options_.confirm_hits) tr.confirmed = true;
    if (tr.hits == options_.moving_origin_hit) tr.origin = tr.position, tr.origin_time = t;
    if (tr.confirmed && !tr.moving && tr.hits >= options_.moving_origin_hit) {
      const double moved = (tr.position - tr.origin).norm(), age = t - tr.origin_time;
      tr.moving = moved >= options_.moving_min_displacement_m &&
                  (age <= 0 || moved >= options_.moving_min_speed_mps * age);
    }
  }

  // Coasting ends after max_coast_s; tentative tracks are not kept through a miss.
  std::erase_if(tracks_, [&](const Track& tr) {
    if (tr.measured) return false;
    if (!tr.confirmed) return true;
    return t - tr.last_measurement > options_.max_coast_s;
  });

  for (size_t j = 0; j < centroids.size(); ++j) {
    if (meas_used[j]) continue;
    Track tr;
    tr.id = next_id_++;
    tr.position = centroids[j];
    tr.covariance = Eigen::Matrix4d::Zero();
    tr.covariance(0, 0) = tr.covariance(1, 1) = r2;
    tr.covariance(2, 2) = tr.covariance(3, 3) = options_.initial_speed_std * options_.initial_speed_std;
    tr.last_update = tr.last_measurement = t;
    tr.hits = 1;
    tr.confirmed = options_.confirm_hits <= 1;
    tr.born = tr.origin = centroids[j];
    tr.born_time = tr.origin_time = t;
    tr.moving = tr.confirmed && options_.moving_min_displacement_m <= 0;
    tr.measured = true;
    tr.measurement_index = static_cast<int>(j);
    tracks_.push_back(tr);
  }
  return tracks_;
}

}  // namespace lookout::grid
