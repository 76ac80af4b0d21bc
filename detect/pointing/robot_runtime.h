// The robot runtime (SPEC §5, paper Fig. 5): one loop that takes moving objects from the
// laser side, tracks them (ObjectTracker), chooses the target (the track nearest to the
// robot, or with TargetChoice::kPersonLikely the nearest person-like one), points the camera with the selected rule (PanPlanner) through a PanUnit,
// predicts the target's image column and, on camera frames, fuses the visual detector's
// boxes with it (|Pu - Tu| < Th_u).
//
// The loop sees its inputs through small interfaces so that each side can be the
// simulator, a log, a camera or a fake in tests: LaserSource, CameraSource and
// FrameDetector (detect/pointing/sources.h), and the PTU as a devices::PanUnit
// (detect/devices/pan_unit.h).
// The loop never stops because the PTU does not answer: the cycle goes on with the last
// known pan and records ptu_ok = false. A cycle's ReadPan and CommandPan share one reply
// timeout (PanUnit::BeginCycle): a command the unit has no time left for is not sent
// (ptu_ok = false) and is retried the next cycle.
//
// Thread safety: a RobotRuntime runs on the calling thread; its sources are used from it.
#pragma once

#include <opencv2/core.hpp>

#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "detect/devices/pan_unit.h"
#include "detect/grid/object_tracker.h"
#include "detect/pointing/camera_geometry.h"
#include "detect/pointing/pan_planner.h"
#include "detect/pointing/sources.h"
#include "detect/pointing/walker_memory.h"

namespace lookout::pointing {

// Which candidate track becomes the target (RuntimeOptions::target_choice).
enum class TargetChoice {
  kNearest,       // the nearest candidate (SPEC §5)
  kPersonLikely,  // the nearest person-like candidate, else the nearest (issue 19)
};
// "nearest" | "person"; throws std::invalid_argument naming the choices.
TargetChoice ParseTargetChoice(const std::string& name);
std::string ToString(TargetChoice choice);

struct RuntimeOptions {
  CameraGeometryOptions camera;
  PanPlannerOptions planner;
  grid::ObjectTrackerOptions tracker;
  double th_u_px = 40;             // fusion threshold Th_u
  // Target choice (SPEC §5 picks the nearest moving object; a track is one while its filter
  // is fed). A confirmed track is a candidate only while
  //  - it was measured within target_max_coast_s: a track coasting longer is a prediction,
  //    e.g. of a person who walked into the laser's blind sector behind the robot (short
  //    gaps of a walker are bridged by the grid's continuation, MovingObjectOptions, so
  //    the default allows two scans);
  //  - it moved at target_min_speed_mps or more, measured as its displacement over the last
  //    target_speed_window_s (over its life when younger, once at least
  //    target_speed_min_span_s old): structure that flickers as "moving" while the robot
  //    drives jitters in place, a walker does not; the edge of a box face that the robot
  //    uncovers as it drives past slides along the face for a few tenths of a second
  //    (0.6 m/s on the moving scenario, t = 37.6 s), hence 0.75 s rather than 0.25 s
  //    (measured, docs/notes/pointing_corners.md). This test is for becoming the target:
  //    the current target stays a candidate while measured (e.g. while turning round), and
  //    so does a track that took over a remembered walker (WalkerMemory::Adopted: it is
  //    known to walk), and a track born within target_heir_gate_m of where a candidate
  //    that is no longer measured was last measured (the tracker lost a walker turning
  //    round and started a new track on it; 0: off);
  // and the current target stays the target unless another candidate is nearer by more
  // than target_switch_margin_m (hysteresis; 0 by measurement: the nearest is the target).
  // 1e9 / 0 / any / 0: every confirmed track, nearest first (the paper's rule).
  // Defaults measured on the simulated scenarios, docs/POINTING.md.
  double target_max_coast_s = 0.05;
  double target_min_speed_mps = 0.3;
  double target_speed_window_s = 1.0;
  double target_speed_min_span_s = 0.75;
  double target_switch_margin_m = 0.0;
  double target_heir_gate_m = 0.5;
  // Among the candidates above (issue 19): kNearest takes the nearest. kPersonLikely takes
  // the nearest candidate whose person score is >= target_min_person_score and, when no
  // candidate passes (no leg classifier ran: LaserFrame::person_scores empty; or nothing
  // person-like is in view), falls back to the nearest candidate, exactly as kNearest. A
  // track's person score is the highest of its measurements' LaserFrame::person_scores over
  // the last target_person_memory_s (0: the latest measurement only): a leg's segment
  // scores with the gait and its occlusions, a wall's does not rise. The hysteresis keeps
  // the current target only against candidates of its own kind (a person-like target
  // against person-like ones; in the fall-back, against all). The predictive rule frames
  // the coming nearest as before, but while the target is person-like the camera does not
  // leave it for a candidate that is not (PlanContext::may_leave).
  // 0: the decision threshold of models/legs_v1.lkleg (Gentle AdaBoost's sign).
  TargetChoice target_choice = TargetChoice::kNearest;
  double target_min_person_score = 0.0;
  double target_person_memory_s = 1.0;
  // Predictive rule, anticipating a switch of target: the candidates (and the robot) are
  // predicted up to anticipation_s ahead, every anticipation_step_s; the first one then
  // nearest and inside the laser's view (laser_fov_rad about the robot's x axis: a track
  // heading into the blind sector behind the robot is about to stop being a candidate)
  // that is not the current target is passed to the planner as the coming target, with
  // the time to the switch (PlanContext::next, next_in_s). Candidates: the measured
  // confirmed tracks (young ones too, for framing only) and, with walker_memory, the
  // walkers the laser lost at its view's edge (WalkerMemory), predicted back into view,
  // e.g. by the robot's turn. 0: off.
  double anticipation_s = 0.6;
  double anticipation_step_s = 0.05;
  double laser_fov_rad = 4.71238898038469;  // 270 deg, the UTM-30LX
  // walker_memory: both rules use it for the target choice (a track that takes over a
  // remembered walker skips the speed test), the predictive rule also as prospects.
  bool walker_memory = true;
  // When the coming target and the current one do not fit in the view together and the
  // switch is a firm one (PlanContext::may_leave), the camera may leave the target before
  // the switch (PanPlanner). false: the target is always kept in view while it is one.
  bool leave_for_next = true;
  WalkerMemoryOptions memory;  // its laser_fov_rad is taken from laser_fov_rad above
  // The robot's twist for the predictions is its displacement over this window of poses.
  double robot_motion_window_s = 0.1;
  double camera_rate_hz = 25;      // frames grabbed at most this often (laser time)
  // Laser-guided detection: search only a strip around Tu, rescaled so that a person at
  // the target's range is 96 px tall (the H96 window convention). Off: whole frames.
  bool roi_detection = true;
  double person_height_m = 1.75;
  double camera_height_m = 1.0;    // Assumption (1): flat ground, camera 1 m high
  double warmup_s = 1.0;           // scoring starts this long after the first scan
  double truth_match_m = 0.5;      // a target within this of the true nearest is correct
  int max_cycles = 0;              // 0: until the laser source ends

  void Validate() const;  // throws std::invalid_argument naming the field
};

struct CycleRecord {
  int cycle = 0;
  double t = 0;
  Pose2D robot;
  double pan = 0;                  // reported by the unit (or last known when !ptu_ok)
  bool ptu_ok = false;
  std::vector<grid::Track> tracks; // confirmed tracks
  std::vector<float> track_person_scores;  // same order as tracks (NaN: none; target_person_memory_s)
  int target_id = -1;              // chosen track, -1 when none
  float target_person_score = std::numeric_limits<float>::quiet_NaN();  // the target's, as above
  bool target_person_like = false; // ... >= target_min_person_score (either choice)
  Eigen::Vector2d target_position{0, 0};
  Eigen::Vector2d target_velocity{0, 0};
  double target_range = 0;
  std::optional<double> pan_command;  // sent this cycle
  double aim_bearing = 0;
  int next_target_id = -1;         // predictive: the coming target anticipated, -1 when none
  bool next_remembered = false;    // ...a walker the laser lost (WalkerMemory), predicted
  double next_in_s = 0;            // ...predicted the nearest this far ahead
  bool left_for_next = false;      // the camera left the target for the coming one
  std::vector<RememberedWalker> remembered;  // the walker memory's entries
  bool target_in_view = false;     // by the track and the reported pan
  double predicted_column = 0;     // Tu, valid when target_in_view
  bool camera_frame = false;       // a frame was grabbed and searched this cycle
  std::vector<cv::Rect> boxes;     // detector boxes (full-image pixels)
  std::vector<cv::Rect> windows;   // the detector window of each box (the same order)
  bool is_pedestrian = false;      // fusion result for the target on this frame
  cv::Rect roi;                    // the searched region (roi_detection)
  // Scoring, when the laser source has truth (after warm-up).
  bool scored = false;
  int truth_nearest_id = -1;
  Eigen::Vector2d truth_nearest_position{0, 0};  // global frame
  bool target_correct = false;
  bool truth_in_view = false;
  bool identification_scored = false;  // frame shows the true nearest unoccluded
  const CameraFrame* frame = nullptr;  // valid during the callback only
};

struct RuntimeSummary {
  int cycles = 0;
  int camera_frames = 0;
  int scored_cycles = 0;
  int target_correct = 0;
  int truth_in_view = 0;
  int identification_frames = 0;
  int identified = 0;
  bool camera_people = false;      // some frame had rendered people (identified_fraction)
  int ptu_failures = 0;            // cycles where the unit did not answer
  int pan_commands = 0;
  int person_like_target_cycles = 0;  // cycles whose target was person-like (either choice)
  double sim_seconds = 0;          // laser time covered
  double wall_seconds = 0;
  double detect_seconds = 0;       // time in the detector
  double camera_seconds = 0;       // time grabbing frames
  double laser_seconds = 0;        // time in the laser source (simulation, grid)
  bool stopped = false;            // Run's stop callback ended the run

  double target_correct_fraction() const;
  double target_in_view_fraction() const;
  std::optional<double> identified_fraction() const;
  double realtime_factor() const;
};

class RobotRuntime {
 public:
  // `camera` and `detector` may be null/empty (laser-only pointing). `set_time`, when
  // given, is called with each scan's time before the PTU is talked to (an emulated unit
  // on a simulated clock). The sources must outlive the runtime.
  RobotRuntime(const RuntimeOptions& options, LaserSource& laser, CameraSource* camera,
               FrameDetector detector, devices::PanUnit& ptu,
               std::function<void(double)> set_time = {});

  // Runs until the laser source ends, max_cycles, or `stop` (when given; polled before
  // each cycle, e.g. a flag a signal handler sets) returns true; the summary then covers
  // the cycles run (RuntimeSummary::stopped says so). Throws std::invalid_argument when a
  // frame's person_scores is neither empty nor as long as its objects.
  RuntimeSummary Run(const std::function<void(const CycleRecord&)>& on_cycle = {},
                     const ProgressCallback& progress = {},
                     const std::function<bool()>& stop = {});

  const CameraGeometry& camera_geometry() const { return geometry_; }

 private:
  struct TrackSample {
    double t;
    Eigen::Vector2d position;
  };
  // The candidate test of RuntimeOptions (coasting, speed over the window of `samples`;
  // `known_walker`: the current target or a track that took over a remembered walker).
  bool Eligible(const grid::Track& track, double t, bool known_walker,
                const std::deque<TrackSample>& samples) const;
  struct Prospect {
    const grid::Track* track;
    bool walker;  // a candidate target, a walker taken over from the memory, or remembered
    bool remembered = false;  // a WalkerMemory entry (out of the laser's view until now)
  };
  struct Switch {
    const Prospect* next = nullptr;
    double in_s = 0;
    // At the laser view's edge: the target is then out of the view, or the next one was
    // out of it a step earlier (not a crossing of two distances, where near-ties make
    // the prediction fragile).
    bool at_view_edge = false;
  };
  // The first prospect predicted to be the nearest inside the laser's view within
  // anticipation_s while not being `target` (RuntimeOptions), or none.
  Switch PredictSwitch(const grid::Track& target, const std::vector<Prospect>& prospects,
                       const Pose2D& robot, const RobotMotion& motion, double t) const;
  std::vector<FrameBox> Detect(const cv::Mat& image, const TargetView& view, cv::Rect* roi);

  RuntimeOptions options_;
  CameraGeometry geometry_;
  PanPlanner planner_;
  WalkerMemoryOptions memory_options_;
  LaserSource& laser_;
  CameraSource* camera_;
  FrameDetector detector_;
  devices::PanUnit& ptu_;
  std::function<void(double)> set_time_;
};

}  // namespace lookout::pointing
