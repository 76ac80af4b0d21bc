// A memory of the walkers the laser lost at the edge of its view (beyond the paper and
// beyond the tracker's coasting). The UTM-30LX sees 270 degrees: a person who walks into
// the 90-degree blind sector behind the robot is dropped by the tracker after its coasting
// time (ObjectTracker, 1 s) and comes back as a new track, found by the grid ~0.4 s after
// it re-enters the view and a candidate target ~0.2 s later. When the robot turns (its
// corners, 45 deg/s in the simulated moving scenario), that person re-enters at the
// view's edge, typically 110-130 degrees from where the camera looks. The memory keeps
// such a walker for `hold_s`, predicted at its last measured velocity in the global
// frame (people keep walking), so that the pointing layer expects it before the grid
// has it (RobotRuntime's switch prediction, predictive rule).
//
// Entries:
//  - made when a walker (a track the runtime had as a candidate target: confirmed, and
//    moving) stops being measured while its last measured bearing was within
//    `edge_margin_rad` of the laser's view edge, or already outside it; a walker lost in the
//    middle of the view (occlusion, a miss) is the tracker's business, not remembered;
//  - removed when the same track is measured again (the tracker bridged the gap), when a
//    track born after the loss is measured within the gate of the prediction (the hand-
//    over: that track is the walker come back, `Adopted`), after `hold_s`, or once the
//    prediction has been inside the laser's view for `reappear_grace_s` with no track
//    found there (the walker turned or stopped: the prediction is wrong).
// Memory entries are predictions, never targets: they do not enter the target choice
// (SPEC §5's target is a moving object the laser measures).
//
// Thread safety: none; owned by the runtime's thread.
#pragma once

#include <Eigen/Core>

#include <map>
#include <set>
#include <vector>

#include "detect/grid/object_tracker.h"
#include "detect/pointing/camera_geometry.h"

namespace lookout::pointing {

struct WalkerMemoryOptions {
  double hold_s = 8.0;               // forget a walker this long after its loss
  double reappear_grace_s = 0.8;     // predicted back in view this long, no track: forget
  double edge_margin_rad = 0.1745;   // 10 deg: lost this close to the view's edge
  double match_gate_m = 1.0;         // hand-over radius around the prediction...
  double match_gate_growth_mps = 0.2;  // ...plus this per second since the loss
  double laser_fov_rad = 4.71238898038469;  // 270 deg, the UTM-30LX, about the robot's x
  // A person is in the laser's view while its centre is this far inside the view's edge:
  // the legs' half extent (0.1 m apart from the centre, ~0.06 m radius). Measured on the
  // moving scenario: 0 -> 0.935 in view, 0.1 / 0.15 / 0.2 m -> 0.963 / 0.963 / 0.962.
  double body_half_width_m = 0.15;

  void Validate() const;  // throws std::invalid_argument naming the field
};

struct RememberedWalker {
  int id = 0;                       // the lost track's id
  double lost_t = 0;                // time of its last measurement
  Eigen::Vector2d position{0, 0};   // global frame, at lost_t
  Eigen::Vector2d velocity{0, 0};   // m/s, at lost_t
  int newest_track_id = 0;          // tracks with a larger id were born after the loss
  double in_view_since = -1;        // first time the prediction was inside the view, or -1

  Eigen::Vector2d At(double t) const { return position + velocity * (t - lost_t); }
  // As a track (coasting since lost_t), for the predictions of the runtime and planner.
  grid::Track AsTrack(double t) const;
};

class WalkerMemory {
 public:
  explicit WalkerMemory(const WalkerMemoryOptions& options = {});

  // One cycle at time t (non-decreasing): `tracks` the tracker's live tracks, `walkers`
  // the tracks that are candidate targets (measured, moving), by id, with their velocity
  // (global frame; the runtime's mean over its speed window: the filter's velocity at the
  // view's edge, from a partly seen body, is off by ~25 %, measured).
  void Update(double t, const Pose2D& robot, const std::vector<grid::Track>& tracks,
              const std::map<int, Eigen::Vector2d>& walkers);

  const std::vector<RememberedWalker>& entries() const { return entries_; }
  // Whether the track took over a remembered walker (it is known to walk).
  bool Adopted(int track_id) const { return adopted_.count(track_id) > 0; }
  // Whether a person at `global` is inside the laser's view from `robot`: its centre at
  // least body_half_width_m inside the view's edge (the laser sees it with a few beams).
  bool InLaserView(const Pose2D& robot, const Eigen::Vector2d& global) const;

  const WalkerMemoryOptions& options() const { return options_; }

 private:
  struct Seen {
    double t;
    Eigen::Vector2d position, velocity;
    double bearing;  // robot frame, at t
  };
  WalkerMemoryOptions options_;
  std::map<int, Seen> walkers_;  // walkers measured, by track id (latest measurement)
  std::vector<RememberedWalker> entries_;
  std::set<int> adopted_;
};

}  // namespace lookout::pointing
