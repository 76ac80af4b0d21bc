#include "detect/pointing/robot_runtime.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "detect/pointing/heir_gate.h"
#include "detect/pointing/pedestrian_fusion.h"
#include "detect/pointing/robot_motion_window.h"

namespace lookout::pointing {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

[[noreturn]] void Bad(const std::string& field, double v, const std::string& why) {
  throw std::invalid_argument("runtime: " + field + " = " + std::to_string(v) + " " + why);
}

}  // namespace

TargetChoice ParseTargetChoice(const std::string& name) {
  if (name == "nearest") return TargetChoice::kNearest;
  if (name == "person") return TargetChoice::kPersonLikely;
  throw std::invalid_argument("target choice '" + name + "': expected nearest or person");
}

std::string ToString(TargetChoice choice) {
  return choice == TargetChoice::kPersonLikely ? "person" : "nearest";
}

void RuntimeOptions::Validate() const {
  camera.Validate();
  planner.Validate();
  tracker.Validate();
  if (!(th_u_px > 0)) Bad("th_u_px", th_u_px, "must be > 0");
  if (!(camera_rate_hz > 0)) Bad("camera_rate_hz", camera_rate_hz, "must be > 0");
  if (!(person_height_m > camera_height_m && camera_height_m > 0))
    Bad("person_height_m", person_height_m, "must exceed camera_height_m > 0");
  if (!(warmup_s >= 0)) Bad("warmup_s", warmup_s, "must be >= 0");
  if (!(truth_match_m > 0)) Bad("truth_match_m", truth_match_m, "must be > 0");
  if (max_cycles < 0) Bad("max_cycles", max_cycles, "must be >= 0");
  if (!(target_max_coast_s >= 0)) Bad("target_max_coast_s", target_max_coast_s, "must be >= 0");
  if (!(target_min_speed_mps >= 0))
    Bad("target_min_speed_mps", target_min_speed_mps, "must be >= 0");
  if (!(target_speed_window_s > 0))
    Bad("target_speed_window_s", target_speed_window_s, "must be > 0");
  if (!(target_speed_min_span_s >= 0))
    Bad("target_speed_min_span_s", target_speed_min_span_s, "must be >= 0");
  if (!(target_heir_gate_m >= 0) || !std::isfinite(target_heir_gate_m))
    Bad("target_heir_gate_m", target_heir_gate_m, "must be >= 0");
  if (!(anticipation_s >= 0)) Bad("anticipation_s", anticipation_s, "must be >= 0");
  if (!(anticipation_step_s > 0))
    Bad("anticipation_step_s", anticipation_step_s, "must be > 0");
  memory.Validate();
  if (!(laser_fov_rad > 0 && laser_fov_rad <= 2 * M_PI)) Bad("laser_fov_rad", laser_fov_rad, "must be in (0, 2 pi]");
  if (!(robot_motion_window_s > 0)) Bad("robot_motion_window_s", robot_motion_window_s, "must be > 0");
  if (!(target_switch_margin_m >= 0))
    Bad("target_switch_margin_m", target_switch_margin_m, "must be >= 0");
  if (target_choice != TargetChoice::kNearest && target_choice != TargetChoice::kPersonLikely)
    Bad("target_choice", static_cast<int>(target_choice), "must be nearest or person");
  if (!std::isfinite(target_min_person_score))
    Bad("target_min_person_score", target_min_person_score, "must be finite");
  if (!(target_person_memory_s >= 0) || !std::isfinite(target_person_memory_s))
    Bad("target_person_memory_s", target_person_memory_s, "must be >= 0");
}

double RuntimeSummary::target_correct_fraction() const {
  return scored_cycles ? static_cast<double>(target_correct) / scored_cycles : 0.0;
}
double RuntimeSummary::target_in_view_fraction() const {
  return scored_cycles ? static_cast<double>(truth_in_view) / scored_cycles : 0.0;
}
std::optional<double> RuntimeSummary::identified_fraction() const {
  if (!camera_people || identification_frames == 0) return std::nullopt;
  return static_cast<double>(identified) / identification_frames;
}
double RuntimeSummary::realtime_factor() const {
  return wall_seconds > 0 ? sim_seconds / wall_seconds : 0.0;
}

RobotRuntime::RobotRuntime(const RuntimeOptions& options, LaserSource& laser,
                           CameraSource* camera, FrameDetector detector, devices::PanUnit& ptu,
                           std::function<void(double)> set_time)
    : options_(options),
      geometry_(options.camera),
      planner_(options.planner),
      memory_options_(options.memory),
      laser_(laser),
      camera_(camera),
      detector_(std::move(detector)),
      ptu_(ptu),
      set_time_(std::move(set_time)) {
  options_.Validate();
  memory_options_.laser_fov_rad = options_.laser_fov_rad;
}

bool RobotRuntime::Eligible(const grid::Track& track, double t, bool known_walker,
                            const std::deque<TrackSample>& samples) const {
  if (t - track.last_measurement > options_.target_max_coast_s) return false;
  // The speed test is for becoming the target: a walker turning round at the end of its
  // path gets nowhere for a moment but stays the target.
  if (options_.target_min_speed_mps <= 0 || known_walker) return true;
  if (samples.size() < 2) return false;
  const double span = samples.back().t - samples.front().t;
  if (span < std::min(options_.target_speed_min_span_s, options_.target_speed_window_s)) return false;
  const double travelled = (samples.back().position - samples.front().position).norm();
  return travelled >= options_.target_min_speed_mps * span;
}

RobotRuntime::Switch RobotRuntime::PredictSwitch(const grid::Track& target,
                                                 const std::vector<Prospect>& prospects,
                                                 const Pose2D& robot, const RobotMotion& motion,
                                                 double t) const {
  // Constant-velocity predictions of the prospects and a constant twist of the robot: the
  // first time within the horizon at which the nearest of those inside the laser's view is
  // not the target (a track walking into the blind sector stops being a candidate; a
  // nearer one closing in, or a remembered walker the robot's turn brings back, becomes
  // the target).
  const double accel = options_.tracker.accel_noise;
  // A person is in the laser's view while its centre is body_half_width_m inside the edge
  // (WalkerMemory::InLaserView): a walker heading out is lost before its centre crosses.
  const auto in_view = [&](const Pose2D& pose, const Eigen::Vector2d& p, double* d) {
    const Eigen::Vector2d local = GlobalToRobot(pose, p);
    *d = local.norm();
    const double margin = std::atan2(memory_options_.body_half_width_m, std::max(*d, 1e-6));
    return std::abs(std::atan2(local.y(), local.x())) < options_.laser_fov_rad / 2 - margin;
  };
  const int steps = static_cast<int>(std::floor(options_.anticipation_s / options_.anticipation_step_s + 1e-9));
  std::set<int> seen_in_view;  // prospects inside the laser's view at an earlier step
  for (int k = 0; k <= steps; ++k) {
    const double tau = k * options_.anticipation_step_s;
    const Pose2D ahead = PredictPose(robot, motion, tau);
    double best_d = std::numeric_limits<double>::infinity();
    const Prospect* best = nullptr;
    double d = 0;
    const bool target_in_view =
        in_view(ahead, grid::ObjectTracker::Predict(target, t + tau, accel).position, &d);
    if (target_in_view) best_d = d;
    std::set<int> in_view_now;
    for (const Prospect& p : prospects) {
      if (p.track->id == target.id) continue;
      if (!in_view(ahead, grid::ObjectTracker::Predict(*p.track, t + tau, accel).position, &d)) continue;
      in_view_now.insert(p.track->id);
      if (d < best_d) {
        best_d = d;
        best = &p;
      }
    }
    if (best) return {best, tau, !target_in_view || (k > 0 && !seen_in_view.count(best->track->id))};
    seen_in_view = std::move(in_view_now);
  }
  return {};
}

std::vector<FrameBox> RobotRuntime::Detect(const cv::Mat& image, const TargetView& view,
                                           cv::Rect* roi) {
  const cv::Rect whole(0, 0, image.cols, image.rows);
  if (!options_.roi_detection || !view.in_view) {
    *roi = whole;
    return detector_(image);
  }
  // Laser-guided search: the laser gives the range, so the person's height in pixels is
  // known (pinhole, flat ground, camera at camera_height_m), and only columns near Tu can
  // satisfy the fusion rule.
  const double f = geometry_.focal_px();
  const double z = std::max(0.3, view.range * std::cos(view.alpha_cam));
  const double h = f * options_.person_height_m / z;
  const double v_feet = image.rows / 2.0 + f * options_.camera_height_m / z;
  const double v_mid = v_feet - h / 2;
  const double half_w = options_.th_u_px + 0.6 * h;
  cv::Rect r(cv::Point(static_cast<int>(std::floor(view.column - half_w)),
                       static_cast<int>(std::floor(v_mid - 0.85 * h))),
             cv::Point(static_cast<int>(std::ceil(view.column + half_w)),
                       static_cast<int>(std::ceil(v_mid + 0.85 * h))));
  r &= whole;
  *roi = r;
  if (r.width < 8 || r.height < 8) return {};
  const double scale = 96.0 / h;  // person -> 96 px, the H96 convention of the window
  cv::Mat patch;
  cv::resize(image(r), patch, cv::Size(), scale, scale,
             scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  std::vector<FrameBox> boxes = detector_(patch);
  // Patch pixels -> the image's.
  const auto back = [&](const cv::Rect& b) {
    return cv::Rect(cv::Point(static_cast<int>(std::lround(b.x / scale)) + r.x,
                              static_cast<int>(std::lround(b.y / scale)) + r.y),
                    cv::Size(static_cast<int>(std::lround(b.width / scale)),
                             static_cast<int>(std::lround(b.height / scale))));
  };
  for (FrameBox& b : boxes) b = {back(b.box), back(b.window)};
  return boxes;
}

RuntimeSummary RobotRuntime::Run(const std::function<void(const CycleRecord&)>& on_cycle,
                                 const ProgressCallback& progress, const std::function<bool()>& stop) {
  RuntimeSummary s;
  grid::ObjectTracker tracker(options_.tracker);
  const auto wall0 = Clock::now();
  double t_first = std::numeric_limits<double>::quiet_NaN();
  double t_last = 0;
  double next_frame_t = std::numeric_limits<double>::quiet_NaN();
  double known_pan = 0;
  double last_command = std::numeric_limits<double>::quiet_NaN();
  PanUnitDynamics dyn{ptu_.pan_speed_rad_s(), ptu_.pan_acceleration_rad_s2(),
                      ptu_.pan_base_speed_rad_s()};
  LaserFrame lf;
  CameraFrame cf;
  std::map<int, std::deque<TrackSample>> history;  // measured positions per track id
  // Per track id: (time, person score) of its scored measurements over target_person_memory_s.
  std::map<int, std::deque<std::pair<double, float>>> person_history;
  const bool by_person = options_.target_choice == TargetChoice::kPersonLikely;
  RobotMotionWindow robot_motion(options_.robot_motion_window_s);
  int target_id = -1;
  WalkerMemory memory(memory_options_);
  std::map<int, Eigen::Vector2d> walkers;  // the previous cycle's candidate targets, velocity
  HeirGate heirs(options_.target_heir_gate_m, options_.target_max_coast_s);
  int leaving_for = -1;   // the camera left the target for this coming one last cycle

  for (;;) {
    if (options_.max_cycles > 0 && s.cycles >= options_.max_cycles) break;
    if (stop && stop()) {
      s.stopped = true;
      break;
    }
    auto t0 = Clock::now();
    if (!laser_.Next(&lf)) break;
    s.laser_seconds += Since(t0);
    if (std::isnan(t_first)) t_first = lf.t;
    t_last = lf.t;

    CycleRecord rec;
    rec.cycle = s.cycles;
    rec.t = lf.t;
    rec.robot = lf.robot;
    if (!lf.person_scores.empty() && lf.person_scores.size() != lf.objects.size())
      throw std::invalid_argument("runtime: laser frame at t = " + std::to_string(lf.t) + " has " +
                                  std::to_string(lf.person_scores.size()) + " person_scores for " +
                                  std::to_string(lf.objects.size()) + " objects");
    tracker.Update(lf.t, lf.objects);
    // The robot's twist from its poses over the last robot_motion_window_s.
    const RobotMotion motion = robot_motion.Update(lf.t, lf.robot);

    if (set_time_) set_time_(lf.t);
    // The cycle's read and command share one reply timeout (PanUnit::BeginCycle): a slow
    // unit delays the next scan by at most that much.
    ptu_.BeginCycle();
    if (const auto pan = ptu_.ReadPan()) {
      known_pan = *pan;
      rec.ptu_ok = true;
      if (std::isnan(last_command)) last_command = known_pan;
    } else {
      ++s.ptu_failures;
    }
    rec.pan = known_pan;
    if (std::isnan(last_command)) last_command = known_pan;

    // Target (SPEC §5): the eligible confirmed track nearest to the robot, with hysteresis.
    const Eigen::Vector2d robot_xy(lf.robot.x, lf.robot.y);
    // Each track's measured positions over the speed window (the oldest kept spans it).
    for (const grid::Track& tr : tracker.tracks()) {
      if (!tr.measured) continue;
      std::deque<TrackSample>& h = history[tr.id];
      h.push_back({lf.t, tr.position});
      while (h.size() > 2 && lf.t - h[1].t >= options_.target_speed_window_s) h.pop_front();
    }
    std::erase_if(history, [&](const auto& kv) {
      return std::none_of(tracker.tracks().begin(), tracker.tracks().end(),
                          [&](const grid::Track& tr) { return tr.id == kv.first; });
    });
    // Each track's person score: the best of its measurements' over the memory.
    for (const grid::Track& tr : tracker.tracks()) {
      if (!tr.measured || tr.measurement_index < 0 ||
          tr.measurement_index >= static_cast<int>(lf.person_scores.size()))
        continue;
      const float score = lf.person_scores[tr.measurement_index];
      if (!std::isnan(score)) person_history[tr.id].push_back({lf.t, score});
    }
    for (auto it = person_history.begin(); it != person_history.end();) {
      auto& h = it->second;
      while (!h.empty() && lf.t - h.front().first > options_.target_person_memory_s + 1e-9) h.pop_front();
      it = h.empty() ? person_history.erase(it) : std::next(it);
    }
    const auto person_score = [&](int id) {
      float best_score = std::numeric_limits<float>::quiet_NaN();
      if (const auto it = person_history.find(id); it != person_history.end())
        for (const auto& [t, score] : it->second)
          if (!(best_score >= score)) best_score = score;
      return best_score;
    };
    const auto person_like = [&](float score) { return score >= options_.target_min_person_score; };
    if (options_.walker_memory) memory.Update(lf.t, lf.robot, tracker.tracks(), walkers);
    // A track born on a lost candidate is its heir, a known walker (heir_gate.h).
    std::vector<int> previous_candidates;
    for (const auto& [id, v] : walkers) previous_candidates.push_back(id);
    heirs.Update(lf.t, tracker.tracks(), previous_candidates,
                 [&history](int id) -> std::optional<HeirGate::Sample> {
                   const auto h = history.find(id);
                   if (h == history.end() || h->second.empty()) return std::nullopt;
                   return HeirGate::Sample{h->second.back().t, h->second.back().position};
                 });
    walkers.clear();
    const grid::Track* target = nullptr;
    const grid::Track* previous = nullptr;
    std::vector<Prospect> prospects;  // measured confirmed tracks, remembered walkers
    std::vector<grid::Track> remembered;
    for (const RememberedWalker& e : memory.entries()) remembered.push_back(e.AsTrack(lf.t));
    double best = std::numeric_limits<double>::infinity();
    // kPersonLikely: the nearest person-like candidate, kept apart from the nearest of all.
    const grid::Track* person_target = nullptr;
    double person_best = std::numeric_limits<double>::infinity();
    bool previous_person_like = false;
    for (const grid::Track& tr : tracker.tracks()) {
      if (!tr.confirmed) continue;
      rec.tracks.push_back(tr);
      const float score = person_score(tr.id);
      rec.track_person_scores.push_back(score);
      const bool measured = lf.t - tr.last_measurement <= options_.target_max_coast_s;
      const bool eligible = Eligible(tr, lf.t, tr.id == target_id || memory.Adopted(tr.id) || heirs.IsHeir(tr.id),
                                     history[tr.id]);
      // A measured track too young for the speed test may be the coming target: framing
      // it early keeps the current target in view and costs nothing if it is structure.
      if (measured) prospects.push_back({&tr, eligible || memory.Adopted(tr.id)});
      if (!eligible) continue;
      const std::deque<TrackSample>& h = history[tr.id];
      const double span = h.size() > 1 ? h.back().t - h.front().t : 0.0;
      // The walker's velocity for the memory: its mean over the speed window.
      walkers[tr.id] = span >= std::min(options_.target_speed_min_span_s,
                                        options_.target_speed_window_s)
                           ? Eigen::Vector2d((h.back().position - h.front().position) / span)
                           : tr.velocity;
      const double d = (tr.position - robot_xy).norm();
      if (tr.id == target_id) {
        previous = &tr;
        previous_person_like = person_like(score);
      }
      if (d < best) {
        best = d;
        target = &tr;
      }
      if (person_like(score) && d < person_best) {
        person_best = d;
        person_target = &tr;
      }
    }
    // The hysteresis keeps the current target against candidates of its own kind only.
    if (by_person && person_target) {
      target = person_target;
      best = person_best;
      if (!previous_person_like) previous = nullptr;
    }
    if (previous && target != previous &&
        (previous->position - robot_xy).norm() <= best + options_.target_switch_margin_m)
      target = previous;
    target_id = target ? target->id : -1;
    const bool target_person_like = target && person_like(person_score(target->id));
    // While a person-like target is followed, no other kind of candidate may draw the
    // camera away from it (the predictive rule's may_leave).
    if (by_person && target_person_like)
      for (Prospect& p : prospects)
        if (p.walker && !person_like(person_score(p.track->id))) p.walker = false;

    rec.remembered = memory.entries();
    TargetView view;
    if (!target) leaving_for = -1;
    if (target) {
      rec.target_id = target->id;
      rec.target_person_score = person_score(target->id);
      rec.target_person_like = target_person_like;
      s.person_like_target_cycles += target_person_like;
      rec.target_position = target->position;
      rec.target_velocity = target->velocity;
      PlanContext context;
      context.robot_motion = motion;
      if (options_.planner.rule == PointingRule::kPredictive && options_.anticipation_s > 0) {
        for (const grid::Track& r : remembered) prospects.push_back({&r, true, true});
        if (const Switch sw = PredictSwitch(*target, prospects, lf.robot, motion, lf.t); sw.next) {
          context.next = sw.next->track;
          context.next_in_s = sw.in_s;
          context.may_leave = options_.leave_for_next && sw.next->walker &&
                              (sw.at_view_edge || sw.next->remembered);
          context.leaving = leaving_for == context.next->id;
          rec.next_target_id = context.next->id;
          rec.next_in_s = sw.in_s;
          rec.next_remembered = sw.next->remembered;
        }
      }
      const PanDecision dec = planner_.Plan(geometry_, lf.robot, *target, lf.t, known_pan,
                                            last_command, dyn, options_.tracker.accel_noise,
                                            context);
      rec.aim_bearing = dec.aim_bearing;
      rec.left_for_next = dec.left_for_next;
      leaving_for = dec.left_for_next ? context.next->id : -1;
      if (dec.command) {
        rec.pan_command = dec.command;
        ++s.pan_commands;
        // A command the unit did not take is retried next cycle (last_command unchanged).
        if (ptu_.CommandPan(*dec.command)) last_command = *dec.command;
        else rec.ptu_ok = false;
      }
      view = geometry_.View(lf.robot, target->position, known_pan);
      rec.target_range = view.range;
      rec.target_in_view = view.in_view;
      rec.predicted_column = view.column;
    }
    ptu_.EndCycle();

    // Camera frames at camera_rate_hz of laser time.
    cf = CameraFrame{};
    bool have_frame = false;
    if (camera_ && (std::isnan(next_frame_t) || lf.t + 1e-9 >= next_frame_t)) {
      // The next frame one period after this one's due time (not after lf.t), so that
      // the frame rate holds on average when scan and frame periods do not divide.
      next_frame_t = std::isnan(next_frame_t) ? lf.t : next_frame_t;
      next_frame_t += 1.0 / options_.camera_rate_hz;
      if (next_frame_t < lf.t) next_frame_t = lf.t + 1.0 / options_.camera_rate_hz;
      t0 = Clock::now();
      have_frame = camera_->Grab(lf.t, lf.robot, known_pan, &cf);
      s.camera_seconds += Since(t0);
      if (have_frame) {
        ++s.camera_frames;
        rec.camera_frame = true;
        rec.frame = &cf;
        if (cf.has_people_truth) s.camera_people = true;
        if (detector_ && target && view.in_view) {
          t0 = Clock::now();
          for (const FrameBox& b : Detect(cf.image, view, &rec.roi)) {
            rec.boxes.push_back(b.box);
            rec.windows.push_back(b.window);
          }
          s.detect_seconds += Since(t0);
          rec.is_pedestrian = FuseTarget(view.column, rec.boxes, options_.th_u_px).is_pedestrian;
        }
      }
    }

    // Scoring against the truth, after the warm-up (the grid needs J scans to see motion).
    if (lf.has_truth && !lf.truth.empty() && lf.t - t_first >= options_.warmup_s) {
      const TruthPerson* nearest = nullptr;
      double nd = std::numeric_limits<double>::infinity();
      for (const TruthPerson& p : lf.truth) {
        const double d = (p.position - robot_xy).norm();
        if (d < nd) {
          nd = d;
          nearest = &p;
        }
      }
      rec.scored = true;
      rec.truth_nearest_id = nearest->id;
      rec.truth_nearest_position = nearest->position;
      rec.target_correct =
          target && (target->position - nearest->position).norm() < options_.truth_match_m;
      rec.truth_in_view = geometry_.View(lf.robot, nearest->position, known_pan).in_view;
      ++s.scored_cycles;
      s.target_correct += rec.target_correct;
      s.truth_in_view += rec.truth_in_view;
      if (have_frame && cf.has_people_truth) {
        for (const VisiblePerson& vp : cf.people) {
          if (vp.id != nearest->id || !vp.unoccluded) continue;
          rec.identification_scored = true;
          ++s.identification_frames;
          s.identified += rec.is_pedestrian && rec.target_correct;
        }
      }
    }

    ++s.cycles;
    if (on_cycle) on_cycle(rec);
    if (progress && s.cycles % 100 == 0) progress({"run", s.cycles, 0});
  }
  s.sim_seconds = std::isnan(t_first) ? 0.0 : t_last - t_first;
  s.wall_seconds = Since(wall0);
  return s;
}

}  // namespace lookout::pointing
