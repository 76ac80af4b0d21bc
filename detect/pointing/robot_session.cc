#include "detect/pointing/robot_session.h"

#include <opencv2/imgcodecs.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>

#include "common/atomic_file.h"
#include "common/image_file.h"
#include "cascade/scoring/scorer_factory.h"
#include "detect/pointing/grid_laser_source.h"
#include "detect/pointing/hokuyo_driver.h"
#include "detect/pointing/ptu_driver.h"
#include "detect/pointing/ptu_emulator.h"
#include "detect/pointing/runtime_render.h"
#include "detect/pointing/simulated_camera.h"
#include "detect/pointing/video_camera.h"

namespace lookout::pointing {
namespace {

nlohmann::json CycleJson(const CycleRecord& r) {
  nlohmann::json j;
  j["cycle"] = r.cycle;
  j["t"] = r.t;
  j["robot"] = {r.robot.x, r.robot.y, r.robot.theta};
  j["pan"] = r.pan;
  j["ptu_ok"] = r.ptu_ok;
  nlohmann::json tracks = nlohmann::json::array();
  for (const auto& tr : r.tracks)
    tracks.push_back({{"id", tr.id}, {"x", tr.position.x()}, {"y", tr.position.y()},
                      {"vx", tr.velocity.x()}, {"vy", tr.velocity.y()},
                      {"measured", tr.measured}});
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
                   {"is_pedestrian", r.camera_frame ? nlohmann::json(r.is_pedestrian) : nlohmann::json()}};
  } else {
    j["target"] = nullptr;
  }
  j["camera_frame"] = r.camera_frame;
  if (r.camera_frame) {
    nlohmann::json boxes = nlohmann::json::array();
    for (const auto& b : r.boxes) boxes.push_back({b.x, b.y, b.width, b.height});
    j["boxes"] = boxes;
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
  vision::DetectorOptions o;
  o.scale_step = config.scale_step;
  o.min_object_height = kRuntimeMinObjectHeight;
  return o;
}

std::optional<vision::PedestrianDetector> MakeRuntimeDetector(const RobotConfig& config) {
  std::shared_ptr<const scoring::WindowScorer> scorer;
  if (!config.detector_model.empty()) scorer = scoring::MakeModelScorer(config.detector_model);
  else if (config.detector_peer != "none") scorer = scoring::MakePeerScorer(config.detector_peer);
  if (!scorer) return std::nullopt;
  return vision::PedestrianDetector(std::move(scorer), RuntimeDetectorOptions(config));
}

SessionResult RunRobotSession(const RobotConfig& config, const ProgressCallback& progress) {
  config.Validate();
  SessionResult result;

  // Laser side.
  std::unique_ptr<datasets::Simulator> simulator;
  std::shared_ptr<datasets::LaserLog> log;
  std::unique_ptr<HokuyoDriver> hokuyo;
  ScanProvider provider;
  if (config.laser_source == "simulator") {
    datasets::SimulatorOptions so;
    so.scenario = datasets::ParseScenarioKind(config.scenario);
    so.seed = config.seed;
    so.duration_s = config.duration_s;
    so.laser.rate_hz = config.laser_rate_hz;
    simulator = std::make_unique<datasets::Simulator>(so);
    provider = SimulatorScans(*simulator);
  } else if (config.laser_source == "hokuyo") {
    // A live UTM-30LX: the driver connects on its first read and reconnects on its own;
    // scans carry the host's steady clock, which is then the run's (and the emulated
    // PTU's) clock. No odometry input yet: the robot stands at the origin.
    HokuyoDriverOptions ho;
    ho.device = config.laser_device;
    ho.timeout_ms = config.laser_timeout_ms;
    hokuyo = std::make_unique<HokuyoDriver>(ho);
    LiveScanOptions lo;
    lo.duration_s = config.duration_s;
    lo.max_silence_s = config.laser_max_silence_s;
    const grid::Pose2D mount{config.laser_mount.x, config.laser_mount.y, config.laser_mount.theta};
    provider = LiveScans(
        [driver = hokuyo.get(), mount](grid::LaserScan* s) {
          if (!driver->ReadScan(s)) return false;
          s->laser_pose = mount;  // the robot at the origin: the laser at its mount
          return true;
        },
        lo);
    result.notes.push_back("laser: UTM-30LX (SCIP 2.0) on " + config.laser_device);
  } else {
    datasets::LaserLogReadOptions read;
    read.ros_topic = config.log_topic;
    read.mount = {config.laser_mount.x, config.laser_mount.y, config.laser_mount.theta};
    log = std::make_shared<datasets::LaserLog>(datasets::ReadLaserLog(config.log, read));
    result.notes.push_back("log: " + log->report.Summary());
    provider = LogScans(log, config.laser_rate_hz);
  }
  GridLaserSourceOptions lo;
  lo.grid.resolution_m = config.grid_resolution_m;
  lo.objects.static_neighbour_radius = config.neighbour_radius;
  lo.objects.track_gate_m = config.track_gate_m;
  GridLaserSource laser(lo, provider);

  // Camera side.
  SimulatedCameraOptions sco;
  sco.width = config.width;
  sco.height = config.height;
  sco.fov_rad = config.fov_deg * std::numbers::pi / 180;
  sco.mount = config.mount;
  std::unique_ptr<CameraSource> camera;
  if (config.camera_source == "simulated") {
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
    camera = std::make_unique<SimulatedCamera>(sco, simulator->scenario(), std::move(crops));
  } else if (config.camera_source == "video") {
    auto v = std::make_unique<VideoCamera>(config.video);
    v->set_size(config.width, config.height);
    camera = std::move(v);
  } else if (config.camera_source == "index") {
    auto v = std::make_unique<VideoCamera>(config.camera_index);
    v->set_size(config.width, config.height);
    camera = std::move(v);
  }

  // Detector: the one sliding-window detector, handed to the loop as a FrameDetector.
  const std::optional<vision::PedestrianDetector> pedestrians = MakeRuntimeDetector(config);
  FrameDetector detector;
  if (pedestrians) {
    detector = [&pedestrians](const cv::Mat& img) {
      std::vector<cv::Rect> boxes;
      for (const auto& d : pedestrians->Detect(img)) boxes.push_back(cv::Rect(d.box));
      return boxes;
    };
    result.notes.push_back("detector: " + pedestrians->scorer().Name());
  }

  // PTU: the emulator runs on the laser's clock so that the unit moves in simulated time
  // however fast the replay goes.
  auto sim_time = std::make_shared<std::atomic<double>>(0.0);
  std::unique_ptr<PtuEmulator> emulator;
  PtuDriverOptions dopt;
  dopt.device = config.ptu_device;
  if (config.ptu_device == "emulator") {
    PtuEmulatorOptions eo;
    eo.resolution_arcsec = config.resolution_arcsec;
    eo.clock = [sim_time] { return sim_time->load(); };
    emulator = std::make_unique<PtuEmulator>(eo);
    emulator->Start();
    dopt.device = emulator->slave_path();
    result.notes.push_back("PTU emulator on " + dopt.device);
  }
  dopt.timeout_ms = config.ptu_timeout_ms;
  dopt.reconnect_interval_ms = config.ptu_reconnect_interval_ms;
  dopt.resolution_arcsec = config.resolution_arcsec;
  dopt.pan_speed_steps = config.speed_steps;
  dopt.pan_acceleration_steps = config.acceleration_steps;
  dopt.pan_base_speed_steps = config.base_speed_steps;
  PtuDriver ptu(dopt);
  try {
    ptu.Connect();
  } catch (const std::exception& e) {
    // The loop runs without the unit and keeps trying to reconnect.
    result.notes.push_back(std::string("PTU not connected at start: ") + e.what());
  }

  RuntimeOptions ro;
  ro.camera.image_width = config.width;
  ro.camera.fov_rad = config.fov_deg * std::numbers::pi / 180;
  ro.camera.column_model = config.column_model;
  ro.camera.mount = config.mount;
  ro.camera.pan_min_rad = ptu.StepsToRadians(static_cast<double>(std::min(ptu.pan_min_steps(), ptu.pan_max_steps())));
  ro.camera.pan_max_rad = ptu.StepsToRadians(static_cast<double>(std::max(ptu.pan_min_steps(), ptu.pan_max_steps())));
  ro.planner.rule = config.rule;
  ro.planner.deadband_fraction = config.deadband_fraction;
  ro.th_u_px = config.th_u_px;
  ro.roi_detection = config.roi_detection;
  ro.target_max_coast_s = config.target_max_coast_s;
  ro.target_min_speed_mps = config.target_min_speed_mps;
  ro.target_speed_min_span_s = config.target_min_span_s;
  ro.target_switch_margin_m = config.target_switch_margin_m;
  ro.target_heir_gate_m = config.target_heir_gate_m;
  ro.anticipation_s = config.anticipation_s;
  ro.walker_memory = config.walker_memory_s > 0;
  if (ro.walker_memory) ro.memory.hold_s = config.walker_memory_s;
  ro.leave_for_next = config.leave_for_next;

  RobotRuntime runtime(ro, laser, camera.get(), detector, ptu,
                       [sim_time](double t) { sim_time->store(t); });
  std::string lines;
  const bool want_json = !config.json.empty();
  const bool want_render = !config.render.empty();
  int camera_cycles = 0;
  result.summary = runtime.Run(
      [&](const CycleRecord& r) {
        if (want_json) lines += CycleJson(r).dump() + "\n";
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
      progress);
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
  j["scenario"] = config.laser_source == "simulator" ? nlohmann::json(config.scenario) : nlohmann::json();
  j["rule"] = ToString(config.rule);
  j["column_model"] = ToString(config.column_model);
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
  j["sim_seconds"] = s.sim_seconds;
  j["wall_seconds"] = s.wall_seconds;
  j["laser_seconds"] = s.laser_seconds;
  j["camera_seconds"] = s.camera_seconds;
  j["detect_seconds"] = s.detect_seconds;
  j["realtime_factor"] = s.realtime_factor();
  j["notes"] = result.notes;
  result.summary_json = j;
  if (want_json) WriteFileAtomically(config.json, lines);
  if (!config.summary.empty()) WriteFileAtomically(config.summary, j.dump(2) + "\n");
  return result;
}

}  // namespace lookout::pointing
