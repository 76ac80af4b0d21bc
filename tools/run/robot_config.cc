#include "tools/run/robot_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <stdexcept>

#include "common/atomic_file.h"
#include "datasets/scenario.h"

namespace lookout::run {
namespace {

[[noreturn]] void Fail(const std::string& name, const YAML::Node& node, const std::string& what) {
  std::string where = name;
  if (node.Mark().line >= 0) where += ":" + std::to_string(node.Mark().line + 1);
  throw std::runtime_error(where + ": " + what);
}

template <typename T>
T As(const std::string& name, const std::string& key, const YAML::Node& node) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    Fail(name, node, "'" + key + "' has a value of the wrong type");
  }
}

using Setter = std::function<void(const YAML::Node&)>;

void Section(const std::string& name, const YAML::Node& root, const std::string& section,
             const std::map<std::string, Setter>& keys) {
  const YAML::Node node = root[section];
  if (!node) return;
  if (!node.IsMap()) Fail(name, node, "'" + section + "' must be a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const auto it = keys.find(key);
    if (it == keys.end()) Fail(name, kv.first, "unknown key '" + section + "." + key + "'");
    try {
      it->second(kv.second);
    } catch (const std::invalid_argument& e) {
      Fail(name, kv.second, "'" + section + "." + key + "': " + e.what());
    }
  }
}

// [x, y, theta_deg] -> a pose in the robot frame (radians).
Pose2D MountOf(const std::string& file, const std::string& key, const YAML::Node& n) {
  if (!n.IsSequence() || n.size() != 3) Fail(file, n, "'" + key + "' must be [x, y, theta_deg]");
  return {As<double>(file, key, n[0]), As<double>(file, key, n[1]), As<double>(file, key, n[2]) * std::numbers::pi / 180};
}

}  // namespace

void RobotConfig::Validate() const {
  auto bad = [](const std::string& f, const std::string& v) {
    throw std::invalid_argument("robot config: " + f + " = " + v + " is not valid");
  };
  if (laser_source != "simulator" && laser_source != "log" && laser_source != "hokuyo")
    bad("laser.source", laser_source + " (expected simulator, log or hokuyo)");
  if (laser_source == "log" && log.empty()) bad("laser.log", "''");
  if (laser_source == "hokuyo" && laser_device.empty()) bad("laser.device", "''");
  if (laser_timeout_ms < 1) bad("laser.timeout_ms", std::to_string(laser_timeout_ms));
  if (!(laser_max_silence_s > 0)) bad("laser.max_silence_s", std::to_string(laser_max_silence_s));
  try {
    datasets::ParseScenarioKind(scenario);  // the simulator's own list of names
  } catch (const std::invalid_argument&) {
    bad("laser.scenario", scenario + " (expected static, moving, crowded or loop)");
  }
  if (!(laser_rate_hz > 0)) bad("laser.rate_hz", std::to_string(laser_rate_hz));
  if (!(duration_s >= 0)) bad("laser.duration_s", std::to_string(duration_s));
  if (!(grid_resolution_m >= 0.005 && grid_resolution_m <= 0.2))
    bad("laser.resolution_m", std::to_string(grid_resolution_m) + " (must be in [0.005, 0.2])");
  if (neighbour_radius < 0) bad("laser.neighbour_radius", std::to_string(neighbour_radius));
  if (!(track_gate_m >= 0)) bad("laser.track_gate_m", std::to_string(track_gate_m));
  if (camera_source != "simulated" && camera_source != "video" && camera_source != "index" &&
      camera_source != "none")
    bad("camera.source", camera_source);
  if (camera_source == "simulated" && laser_source != "simulator")
    bad("camera.source", "simulated (needs laser.source: simulator)");
  if (camera_source == "video" && video.empty()) bad("camera.video", "''");
  if (width < 16) bad("camera.width", std::to_string(width));
  if (height < 16) bad("camera.height", std::to_string(height));
  if (!(fov_deg > 0 && fov_deg < 170)) bad("camera.fov_deg", std::to_string(fov_deg));
  if (detector_peer != "opencv-default" && detector_peer != "dt-svm" && detector_peer != "none")
    bad("detector.peer", detector_peer);
  if (!(scale_step > 1)) bad("detector.scale_step", std::to_string(scale_step));
  if (ptu_device.empty()) bad("ptu.device", "''");
  if (ptu_timeout_ms < 1) bad("ptu.timeout_ms", std::to_string(ptu_timeout_ms));
  if (!(resolution_arcsec > 0)) bad("ptu.resolution_arcsec", std::to_string(resolution_arcsec));
  if (!(speed_steps > 0)) bad("ptu.speed_steps", std::to_string(speed_steps));
  if (!(acceleration_steps > 0)) bad("ptu.acceleration_steps", std::to_string(acceleration_steps));
  if (!(base_speed_steps >= 0 && base_speed_steps <= speed_steps))
    bad("ptu.base_speed_steps", std::to_string(base_speed_steps) + " (must be in [0, speed_steps])");
  if (!(th_u_px > 0)) bad("pointing.th_u_px", std::to_string(th_u_px));
  if (!(deadband_fraction >= 0 && deadband_fraction < 1))
    bad("pointing.deadband_fraction", std::to_string(deadband_fraction));
  if (!(target_max_coast_s >= 0)) bad("pointing.target_max_coast_s", std::to_string(target_max_coast_s));
  if (!(target_min_speed_mps >= 0))
    bad("pointing.target_min_speed_mps", std::to_string(target_min_speed_mps));
  if (!(anticipation_s >= 0)) bad("pointing.anticipation_s", std::to_string(anticipation_s));
  if (!(target_min_span_s >= 0)) bad("pointing.target_min_span_s", std::to_string(target_min_span_s));
  if (!(walker_memory_s >= 0)) bad("pointing.walker_memory_s", std::to_string(walker_memory_s));
  if (!(target_switch_margin_m >= 0))
    bad("pointing.target_switch_margin_m", std::to_string(target_switch_margin_m));
  if (!(target_heir_gate_m >= 0)) bad("pointing.target_heir_gate_m", std::to_string(target_heir_gate_m));
  if (render_every < 1) bad("output.render_every", std::to_string(render_every));
}

RobotConfig ParseRobotConfig(const std::string& yaml, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  RobotConfig c;
  if (!root || root.IsNull()) return c;
  if (!root.IsMap()) throw std::runtime_error(name + ": the configuration must be a YAML map");
  static const char* kSections[] = {"laser", "camera", "detector", "ptu", "pointing", "output"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(std::begin(kSections), std::end(kSections), key) == std::end(kSections))
      Fail(name, kv.first, "unknown key '" + key + "'");
  }
  auto str = [&](std::string* out, const std::string& k) {
    return [&, out, k](const YAML::Node& n) { *out = As<std::string>(name, k, n); };
  };
  auto num = [&](double* out, const std::string& k) {
    return [&, out, k](const YAML::Node& n) { *out = As<double>(name, k, n); };
  };
  auto integer = [&](int* out, const std::string& k) {
    return [&, out, k](const YAML::Node& n) { *out = As<int>(name, k, n); };
  };
  Section(name, root, "laser",
          {{"source", str(&c.laser_source, "laser.source")},
           {"scenario", str(&c.scenario, "laser.scenario")},
           {"seed", [&](const YAML::Node& n) { c.seed = As<unsigned long>(name, "laser.seed", n); }},
           {"duration_s", num(&c.duration_s, "laser.duration_s")},
           {"log", str(&c.log, "laser.log")},
           {"topic", str(&c.log_topic, "laser.topic")},
           {"device", str(&c.laser_device, "laser.device")},
           {"mount", [&](const YAML::Node& n) { c.laser_mount = MountOf(name, "laser.mount", n); }},
           {"timeout_ms", integer(&c.laser_timeout_ms, "laser.timeout_ms")},
           {"max_silence_s", num(&c.laser_max_silence_s, "laser.max_silence_s")},
           {"rate_hz", num(&c.laser_rate_hz, "laser.rate_hz")},
           {"resolution_m", num(&c.grid_resolution_m, "laser.resolution_m")},
           {"neighbour_radius", integer(&c.neighbour_radius, "laser.neighbour_radius")},
           {"track_gate_m", num(&c.track_gate_m, "laser.track_gate_m")}});
  Section(name, root, "camera",
          {{"source", str(&c.camera_source, "camera.source")},
           {"video", str(&c.video, "camera.video")},
           {"index", integer(&c.camera_index, "camera.index")},
           {"people_crops", str(&c.people_crops, "camera.people_crops")},
           {"width", integer(&c.width, "camera.width")},
           {"height", integer(&c.height, "camera.height")},
           {"fov_deg", num(&c.fov_deg, "camera.fov_deg")}});
  Section(name, root, "detector",
          {{"peer", str(&c.detector_peer, "detector.peer")},
           {"model", str(&c.detector_model, "detector.model")},
           {"scale_step", num(&c.scale_step, "detector.scale_step")}});
  Section(name, root, "ptu",
          {{"device", str(&c.ptu_device, "ptu.device")},
           {"timeout_ms", integer(&c.ptu_timeout_ms, "ptu.timeout_ms")},
           {"reconnect_interval_ms", integer(&c.ptu_reconnect_interval_ms, "ptu.reconnect_interval_ms")},
           {"resolution_arcsec", num(&c.resolution_arcsec, "ptu.resolution_arcsec")},
           {"speed_steps", num(&c.speed_steps, "ptu.speed_steps")},
           {"acceleration_steps", num(&c.acceleration_steps, "ptu.acceleration_steps")},
           {"base_speed_steps", num(&c.base_speed_steps, "ptu.base_speed_steps")}});
  Section(name, root, "pointing",
          {{"rule", [&](const YAML::Node& n) {
              c.rule = pointing::ParsePointingRule(As<std::string>(name, "pointing.rule", n)); }},
           {"column_model", [&](const YAML::Node& n) {
              c.column_model = pointing::ParseColumnModel(As<std::string>(name, "pointing.column_model", n)); }},
           {"th_u_px", num(&c.th_u_px, "pointing.th_u_px")},
           {"roi_detection", [&](const YAML::Node& n) {
              c.roi_detection = As<bool>(name, "pointing.roi_detection", n); }},
           {"mount", [&](const YAML::Node& n) { c.mount = MountOf(name, "pointing.mount", n); }},
           {"deadband_fraction", num(&c.deadband_fraction, "pointing.deadband_fraction")},
           {"target_max_coast_s", num(&c.target_max_coast_s, "pointing.target_max_coast_s")},
           {"target_min_speed_mps", num(&c.target_min_speed_mps, "pointing.target_min_speed_mps")},
           {"target_min_span_s", num(&c.target_min_span_s, "pointing.target_min_span_s")},
           {"target_switch_margin_m", num(&c.target_switch_margin_m, "pointing.target_switch_margin_m")},
           {"target_heir_gate_m", num(&c.target_heir_gate_m, "pointing.target_heir_gate_m")},
           {"anticipation_s", num(&c.anticipation_s, "pointing.anticipation_s")},
           {"walker_memory_s", num(&c.walker_memory_s, "pointing.walker_memory_s")},
           {"leave_for_next", [&](const YAML::Node& n) {
              c.leave_for_next = As<bool>(name, "pointing.leave_for_next", n); }}});
  Section(name, root, "output",
          {{"json", str(&c.json, "output.json")},
           {"summary", str(&c.summary, "output.summary")},
           {"render", str(&c.render, "output.render")},
           {"render_every", integer(&c.render_every, "output.render_every")}});
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(name + ": " + e.what());
  }
  return c;
}

RobotConfig ReadRobotConfig(const std::filesystem::path& path) {
  return ParseRobotConfig(ReadFile(path), path.string());
}

}  // namespace lookout::run
