// Tracks of moving objects across scans (beyond the paper, which names multi-target
// tracking with prediction as future work): each scan's object centroids (global frame)
// are associated with the existing tracks, every track has a stable id and a constant-
// velocity Kalman filter (state x, y, vx, vy; white-acceleration process noise), tracks
// coast through short occlusions on their prediction and are dropped after `max_coast_s`
// without a measurement. The input is a plain list of 2D centroids plus a time, so the
// tracker does not depend on how the objects were found.
//
// Association: global nearest neighbour, greedy on the distance between each track's
// prediction and each centroid, within a gate that widens with the time a track has
// coasted; an unmatched centroid starts a tentative track, confirmed after
// `confirm_hits` measurements.
//
// Consistent motion (issue 19): a track is `moving` once it is confirmed and its filtered
// position has moved at least moving_min_displacement_m from where it was born (or, with
// moving_origin_hit > 1, from its filtered position at that measurement), at a net speed
// (that distance over the time since) of at least moving_min_speed_mps; it stays moving for
// the rest of its life. Ghosts on structure (walls smeared by drift, grazing surfaces)
// flicker around one spot or jump between spots, and do not pass; a walker does within
// ~0.3 s.
//
// Thread safety: none; one thread owns a tracker. Predict() is const.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace lookout::grid {

struct ObjectTrackerOptions {
  double gate_m = 0.8;               // association radius around a track's prediction
  double gate_growth_m_per_s = 1.0;  // extra radius per second of coasting
  double accel_noise = 2.0;          // process noise, m/s^2 (std of white acceleration)
  double measurement_noise_m = 0.05; // centroid noise (std), metres
  double initial_speed_std = 1.5;    // velocity std of a new track, m/s
  double max_coast_s = 1.0;          // dropped after this long without a measurement
  int confirm_hits = 3;              // measurements before a track is confirmed
  // Track::moving (above); 0 and 0: every confirmed track is moving. 0.3 m: more than a
  // leg's swing or a ghost's jitter on a wall at 3 cm, less than a walker's 0.3 s.
  double moving_min_displacement_m = 0.3;
  double moving_min_speed_mps = 0.2;  // slower than a slow walker (0.3 m/s), faster than a ghost's drift
  // Where that displacement is measured from: the track's moving_origin_hit-th measurement
  // (1: where it was born). A tentative track takes whatever lies in its gate, so on a
  // slow scanner on a moving robot (1.5 Hz, 0.6 m between scans: csail.log) a ghost's
  // track is often born on one piece of clutter and jumps to the next, then stays there:
  // the jump alone passed the test. From the confirmation on (confirm_hits), the track has
  // to move on its own (docs/GRID.md, "Scan matching and track evidence").
  int moving_origin_hit = 1;

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

struct Track {
  int id = 0;                       // unique over the tracker's life, from 1
  Eigen::Vector2d position{0, 0};   // filtered, global frame, at last_update
  Eigen::Vector2d velocity{0, 0};   // m/s
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();
  double last_update = 0;           // time of the state above (a measurement or coasting)
  double last_measurement = 0;      // time of the last associated centroid
  int hits = 0;                     // measurements associated so far
  bool confirmed = false;
  bool measured = false;            // associated with a centroid in the latest Update
  int measurement_index = -1;       // that centroid's index in the latest Update, or -1
  Eigen::Vector2d born{0, 0};       // its first measurement
  double born_time = 0;             // ... and that time
  Eigen::Vector2d origin{0, 0};     // its moving_origin_hit-th measurement (filtered), where `moving` measures from
  double origin_time = 0;           // ... and that time
  bool moving = false;              // moved consistently (see above); stays true
};

class ObjectTracker {
 public:
  explicit ObjectTracker(const ObjectTrackerOptions& options = {});

  // One scan at time `t` (seconds, non-decreasing; an earlier time is treated as equal to
  // the last one). Returns the live tracks, confirmed or not, ordered by id.
  const std::vector<Track>& Update(double t, const std::vector<Eigen::Vector2d>& centroids);

  const std::vector<Track>& tracks() const { return tracks_; }
  // The track's state propagated to time t (t >= track.last_update; earlier t: unchanged).
  static Track Predict(const Track& track, double t, double accel_noise);
  Track Predict(const Track& track, double t) const { return Predict(track, t, options_.accel_noise); }

  const ObjectTrackerOptions& options() const { return options_; }

 private:
  ObjectTrackerOptions options_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
  double last_t_ = 0;
  bool started_ = false;
};

}  // namespace lookout::grid
