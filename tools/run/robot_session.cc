#include "tools/run/robot_session.h"

#include <opencv2/imgcodecs.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "common/atomic_file.h"
#include "common/image_file.h"
#include "common/output_stream.h"
#include "cascade/scoring/cascade_window_scorer.h"
#include "cascade/scoring/scorer_factory.h"
#include "tools/run/bundle.h"
#include "tools/run/grid_laser_source.h"
#include "detect/devices/hokuyo_driver.h"
#include "detect/devices/ptu_driver.h"
#include "detect/devices/emulation/ptu_emulator.h"
#include "detect/pointing/runtime_render.h"
#include "tools/run/simulated_camera.h"
#include "detect/devices/video_camera.h"

namespace lookout::run {

using devices::HokuyoDriver;
using devices::HokuyoDriverOptions;
using devices::HokuyoStats;
using devices::PtuDriver;
using devices::PtuDriverOptions;
using devices::PtuEmulator;
using devices::PtuEmulatorOptions;
using pointing::CameraFrame;
using pointing::CameraSource;
using pointing::CycleRecord;
using pointing::FrameDetector;
using pointing::RobotRuntime;
using pointing::RuntimeOptions;
using pointing::RuntimeSummary;

namespace {

// A video file or camera as the runtime's camera: its frames do not depend on the pan and
// show no known people.
class VideoCameraSource : public CameraSource {
 public:
  template <typename Source>
  VideoCameraSource(const Source& source, int width, int height) : camera_(source) {
    camera_.set_size(width, height);
  }
  bool Grab(double, const Pose2D&, double, CameraFrame* frame) override {
    if (!camera_.Read(&frame->image)) return false;
    frame->has_people_truth = false;
    frame->people.clear();
    return true;
  }

 private:
  devices::VideoCamera camera_;
};

nlohmann::json CycleJson(const CycleRecord& r) {
  nlohmann::json j;
  j["cycle"] = r.cycle;
  j["t"] = r.t;
  j["robot"] = {r.robot.x, r.robot.y, r.robot.theta};
  j["pan"] = r.pan;
  j["ptu_ok"] = r.ptu_ok;
  // A person score: null when none (NaN has no JSON spelling).
  const auto score = [](float v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  nlohmann::json tracks = nlohmann::json::array();
  for (size_t i = 0; i < r.tracks.size(); ++i) {
    const auto& tr = r.tracks[i];
    tracks.push_back({{"id", tr.id}, {"x", tr.position.x()}, {"y", tr.position.y()},
                      {"vx", tr.velocity.x()}, {"vy", tr.velocity.y()},
                      {"measured", tr.measured},
                      {"person_score", score(i < r.track_person_scores.size() ? r.track_person_scores[i]
                                                                                : std::numeric_limits<float>::quiet_NaN())}});
  }
  j["tracks"] = tracks;
  nlohmann::json remembered = nlohmann::json::array();
  for (const auto& e : r.remembered) {
    const Eigen::Vector2d p = e.At(r.t);
    remembered.push_back({{"id", e.id}, {"x", p.x()}, {"y", p.y()}, {"lost_t", e.lost_t}});
  }
  j["remembered"] = remembered;
  if (r.target_id >= 0) {
    j["target"] = {{"id", r.target_id},
                   {"x", r.target_position.x()}, {"y", r.target_position.y()},
                   {"vx", r.target_velocity.x()}, {"vy", r.target_velocity.y()},
                   {"range", r.target_range},
                   {"pan_command", r.pan_command ? nlohmann::json(*r.pan_command) : nlohmann::json()},
                   {"in_view", r.target_in_view},
                   {"next_id", r.next_target_id >= 0 ? nlohmann::json(r.next_target_id) : nlohmann::json()},
                   {"next_remembered", r.next_remembered},
                   {"next_in_s", r.next_in_s},
                   {"left_for_next", r.left_for_next},
                   {"aim_bearing", r.aim_bearing},
                   {"predicted_column", r.target_in_view ? nlohmann::json(r.predicted_column) : nlohmann::json()},
                   {"is_pedestrian", r.camera_frame ? nlohmann::json(r.is_pedestrian) : nlohmann::json()},
                   {"person_score", score(r.target_person_score)},
                   {"person_like", r.target_person_like}};
  } else {
    j["target"] = nullptr;
  }
  j["camera_frame"] = r.camera_frame;
  if (r.camera_frame) {
    nlohmann::json boxes = nlohmann::json::array();
    for (const auto& b : r.boxes) boxes.push_back({b.x, b.y, b.width, b.height});
    j["boxes"] = boxes;
    // The window each box came from, in the same order (the person box sits in it).
    nlohmann::json windows = nlohmann::json::array();
    for (const auto& w : r.windows) windows.push_back({w.x, w.y, w.width, w.height});
    j["windows"] = windows;
  }
  if (r.scored) {
    j["truth"] = {{"nearest_id", r.truth_nearest_id},
                  {"x", r.truth_nearest_position.x()}, {"y", r.truth_nearest_position.y()},
                  {"target_correct", r.target_correct},
                  {"in_view", r.truth_in_view}};
  }
  return j;
}

}  // namespace

vision::DetectorOptions RuntimeDetectorOptions(const RobotConfig& config) {
  vision::DetectorOptions o = config.detector;
  o.threads = 1;
  return o;
}

std::optional<vision::PedestrianDetector> MakeRuntimeDetector(const RobotConfig& config) {
  std::shared_ptr<const scoring::WindowScorer> scorer;
  if (!config.detector_bundle.empty()) {
    // The model inside the bundle, by the name it had when it was exported.
    const Bundle b = LoadBundle(config.detector_bundle);
    if (b.model.weighted) scorer = std::make_shared<scoring::CascadeWindowScorer>(*b.model.weighted, b.model_name);
    else scorer = std::make_shared<scoring::CascadeWindowScorer>(b.model.classical, b.model_name);
  } else if (!config.detector_model.empty() || config.detector_peer.empty()) {
    // Neither a model nor a peer named: the shipped runtime model.
    scorer = scoring::MakeModelScorer(
        config.detector_model.empty() ? ShippedRuntimeModel() : std::filesystem::path(config.detector_model));
  } else if (config.detector_peer != "none") {
    scorer = scoring::MakePeerScorer(config.detector_peer);
  }
  if (!scorer) return std::nullopt;
  return vision::PedestrianDetector(std::move(scorer), RuntimeDetectorOptions(config));
}

SessionResult RunRobotSession(const RobotConfig& config, const ProgressCallback& progress,
                              const std::function<bool()>& stop, SessionHooks* hooks) {
  config.Validate();
  SessionResult result;

  // Laser side.
  std::unique_ptr<datasets::Simulator> simulator;
  std::shared_ptr<datasets::LaserLog> log;
  std::unique_ptr<HokuyoDriver> hokuyo;
  ScanProvider provider;
  if (hooks && hooks->laser) {
    provider = hooks->laser;
  } else if (config.laser_source == "simulator") {
    simulator = std::make_unique<datasets::Simulator>(config.simulator);
    provider = SimulatorScans(*simulator);
  } else if (config.laser_source == "hokuyo") {
    // A live UTM-30LX: the driver connects on its first read and reconnects on its own;
    // scans carry the host's steady clock, which is then the run's (and the emulated
    // PTU's) clock. No odometry input yet: the robot stands at the origin.
    hokuyo = std::make_unique<HokuyoDriver>(config.hokuyo);
    LiveScanOptions lo = config.live;
    lo.duration_s = config.simulator.duration_s;  // laser.duration_s: one key for every source
    const Pose2D mount = config.log_read.mount;
    provider = LiveScans(
        [driver = hokuyo.get(), mount](LaserScan* s) {
          if (!driver->ReadScan(s)) return false;
          s->laser_pose = mount;  // the robot at the origin: the laser at its mount
          return true;
        },
        lo, stop);
    result.notes.push_back("laser: UTM-30LX (SCIP 2.0) on " + config.hokuyo.device);
  } else {
    log = std::make_shared<datasets::LaserLog>(datasets::ReadLaserLog(config.log, config.log_read));
    result.notes.push_back("log: " + log->report.Summary());
    provider = LogScans(log, config.simulator.laser.rate_hz);
  }
  GridLaserSourceOptions laser_options = config.grid;
  if (!config.leg_model.empty()) {
    laser_options.legs.model = std::make_shared<const grid::LegModel>(grid::LoadLegModel(config.leg_model));
    result.notes.push_back("leg model: " + config.leg_model + " (person_score per object" +
                           (laser_options.legs.add_legs ? ", leg rules on)" : ")"));
  }
  if (config.runtime.target_choice == pointing::TargetChoice::kPersonLikely && config.leg_model.empty())
    result.notes.push_back(
        "pointing.target_choice person without laser.leg_model: no object has a person score, "
        "every target is the nearest");
  GridLaserSource laser(laser_options, provider);

  // Camera side.
  SimulatedCameraOptions sco = config.camera;
  sco.mount = config.runtime.camera.mount;  // the camera rides on the PTU
  std::unique_ptr<CameraSource> camera;
  if (hooks && hooks->camera) {
    camera = std::move(hooks->camera);
  } else if (config.camera_source == "simulated") {
    std::vector<cv::Mat> crops;
    if (!config.people_crops.empty()) {
      int skipped = 0;
      crops = LoadPersonCrops(config.people_crops, &skipped);
      result.notes.push_back("person crops: " + std::to_string(crops.size()) + " loaded, " +
                             std::to_string(skipped) + " skipped, from " + config.people_crops);
    } else {
      result.notes.push_back(
          "no person crops given (--people-crops): the simulated camera renders no people, "
          "identified_fraction is null");
    }
    if (!simulator) throw std::invalid_argument("camera.source simulated needs the simulator's scans (laser.source simulator)");
    camera = std::make_unique<SimulatedCamera>(sco, simulator->scenario(), std::move(crops));
  } else if (config.camera_source == "video") {
    camera = std::make_unique<VideoCameraSource>(config.video, config.camera.width, config.camera.height);
  } else if (config.camera_source == "index") {
    camera = std::make_unique<VideoCameraSource>(config.camera_index, config.camera.width, config.camera.height);
  }

  // Detector: the one sliding-window detector, handed to the loop as a FrameDetector.
  const std::optional<vision::PedestrianDetector> pedestrians = MakeRuntimeDetector(config);
  FrameDetector detector;
  if (pedestrians) {
    detector = [&pedestrians](const cv::Mat& img) {
      std::vector<pointing::FrameBox> boxes;
      for (const auto& d : pedestrians->Detect(img)) boxes.push_back({cv::Rect(d.box), cv::Rect(d.window)});
      return boxes;
    };
    result.notes.push_back("detector: " + pedestrians->scorer().Name());
  }

  // PTU: the emulator runs on the laser's clock so that the unit moves in simulated time
  // however fast the replay goes.
  auto sim_time = std::make_shared<std::atomic<double>>(0.0);
  std::unique_ptr<PtuEmulator> emulator;
  PtuDriverOptions dopt = config.ptu;
  if (config.ptu.device == "emulator") {
    PtuEmulatorOptions eo;
    eo.resolution_arcsec = config.ptu.resolution_arcsec;
    eo.clock = [sim_time] { return sim_time->load(); };
    emulator = std::make_unique<PtuEmulator>(eo);
    emulator->Start();
    dopt.device = emulator->slave_path();
    result.notes.push_back("PTU emulator on " + dopt.device);
  }
  PtuDriver ptu(dopt);
  try {
    ptu.Connect();
  } catch (const std::exception& e) {
    // The loop runs without the unit and keeps trying to reconnect.
    result.notes.push_back(std::string("PTU not connected at start: ") + e.what());
  }

  RuntimeOptions ro = config.runtime;
  ro.camera.image_width = config.camera.width;
  ro.camera.fov_rad = config.camera.fov_rad;
  ro.camera.pan_min_rad = ptu.StepsToRadians(static_cast<double>(std::min(ptu.pan_min_steps(), ptu.pan_max_steps())));
  ro.camera.pan_max_rad = ptu.StepsToRadians(static_cast<double>(std::max(ptu.pan_min_steps(), ptu.pan_max_steps())));

  RobotRuntime runtime(ro, laser, camera.get(), detector, ptu,
                       [sim_time](double t) { sim_time->store(t); });
  // Opened before the loop: a path that cannot be written fails the run at once.
  LineWriter lines;
  if (!config.json.empty()) lines = LineWriter(config.json);
  const bool want_render = !config.render.empty();
  int camera_cycles = 0;
  result.summary = runtime.Run(
      [&](const CycleRecord& r) {
        lines.Write(CycleJson(r).dump());
        if (hooks && hooks->on_cycle) hooks->on_cycle(r, laser);
        if (want_render && r.camera_frame && camera_cycles++ % config.render_every == 0) {
          const cv::Mat view = laser.RenderView(
              r.robot, r.target_id >= 0 ? std::optional<Eigen::Vector2d>(r.target_position)
                                        : std::nullopt);
          const cv::Mat img = RenderSideBySide(view, r.frame ? r.frame->image : cv::Mat(), r,
                                               ro.th_u_px);
          char name[64];
          std::snprintf(name, sizeof name, "run_%05d.png", r.cycle);
          WriteImageAtomically(std::filesystem::path(config.render) / name, img);
          ++result.renders;
        }
      },
      progress, stop);
  const bool interrupted = result.summary.stopped || (stop && stop());
  if (interrupted) result.notes.push_back("interrupted after " + std::to_string(result.summary.cycles) + " cycles");
  if (emulator) emulator->Stop();
  if (hokuyo) {
    const HokuyoStats& hs = hokuyo->stats();
    result.notes.push_back("laser: " + std::to_string(hs.scans) + " scans, " + std::to_string(hs.checksum_errors) +
                           " checksum errors, " + std::to_string(hs.malformed) + " malformed, " +
                           std::to_string(hs.timeouts) + " timeouts, " + std::to_string(hs.reconnects) +
                           " reconnects" + (hokuyo->last_error().empty() ? "" : "; last error: " + hokuyo->last_error()));
  }

  const RuntimeSummary& s = result.summary;
  nlohmann::json j;
  j["scenario"] = simulator ? nlohmann::json(datasets::ScenarioName(config.simulator.scenario)) : nlohmann::json();
  j["rule"] = ToString(config.runtime.planner.rule);
  j["column_model"] = ToString(config.runtime.camera.column_model);
  j["cycles"] = s.cycles;
  j["camera_frames"] = s.camera_frames;
  j["scored_cycles"] = s.scored_cycles;
  j["target_correct_fraction"] = s.scored_cycles ? nlohmann::json(s.target_correct_fraction()) : nlohmann::json();
  j["target_in_view_fraction"] = s.scored_cycles ? nlohmann::json(s.target_in_view_fraction()) : nlohmann::json();
  const auto idf = s.identified_fraction();
  j["identified_fraction"] = idf ? nlohmann::json(*idf) : nlohmann::json();
  j["identification_frames"] = s.identification_frames;
  j["ptu_failures"] = s.ptu_failures;
  j["pan_commands"] = s.pan_commands;
  j["target_choice"] = ToString(config.runtime.target_choice);
  j["leg_model"] = config.leg_model.empty() ? nlohmann::json() : nlohmann::json(config.leg_model);
  j["person_like_target_cycles"] = s.person_like_target_cycles;
  j["sim_seconds"] = s.sim_seconds;
  j["wall_seconds"] = s.wall_seconds;
  j["laser_seconds"] = s.laser_seconds;
  j["camera_seconds"] = s.camera_seconds;
  j["detect_seconds"] = s.detect_seconds;
  j["realtime_factor"] = s.realtime_factor();
  j["interrupted"] = interrupted;
  j["notes"] = result.notes;
  result.summary_json = j;
  if (!config.summary.empty()) WriteOutput(config.summary, j.dump(2) + "\n");
  return result;
}

}  // namespace lookout::run
