#include "tools/run/robot_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>
#include <type_traits>

#include "common/atomic_file.h"
#include "common/shortest_number.h"
#include "datasets/scenario.h"
#include "cascade/scoring/scorer_factory.h"

namespace lookout::run {
namespace {

constexpr const char* kSections[] = {"laser", "camera", "detector", "ptu", "pointing", "output"};

[[noreturn]] void Fail(const std::string& name, const YAML::Node& node, const std::string& what) {
  std::string where = name;
  if (node.Mark().line >= 0) where += ":" + std::to_string(node.Mark().line + 1);
  throw std::runtime_error(where + ": " + what);
}

// Degrees from radians for the file: 12 significant digits, so that 60 deg stored as
// 60 * pi / 180 writes 60 again (and reads back to the same radians).
std::string Degrees(double rad) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", rad * 180 / std::numbers::pi);
  return buf;
}
double Radians(double deg) { return deg * std::numbers::pi / 180; }

// As YAML writes it: plain when that reads back as the same string, quoted otherwise.
std::string Quoted(const std::string& s) {
  YAML::Emitter e;
  e << s;
  return e.c_str();
}

template <typename T>
std::string Text(const T& v) {
  if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::string>) return Quoted(v);
  else if constexpr (std::is_floating_point_v<T>) return ShortestText(v);
  else return std::to_string(v);
}

// A key whose field is `field(config)`, read and written as YAML's own type.
template <typename F>
RobotConfigKey Field(const char* section, const char* key, F field, const char* comment) {
  using T = std::remove_cvref_t<decltype(field(std::declval<RobotConfig&>()))>;
  return {section, key, comment,
          [field](RobotConfig& c, const YAML::Node& n) { field(c) = n.as<T>(); },
          [field](const RobotConfig& c) { return Text(field(c)); }};
}

// An angle: degrees in the file, radians in the field.
template <typename F>
RobotConfigKey Angle(const char* section, const char* key, F field, const char* comment) {
  return {section, key, comment,
          [field](RobotConfig& c, const YAML::Node& n) { field(c) = Radians(n.as<double>()); },
          [field](const RobotConfig& c) { return Degrees(field(c)); }};
}

// A pose in the robot frame: [x, y, theta_deg] in the file.
template <typename F>
RobotConfigKey Mount(const char* section, const char* key, F field, const char* comment) {
  return {section, key, comment,
          [field](RobotConfig& c, const YAML::Node& n) {
            if (!n.IsSequence() || n.size() != 3) throw std::invalid_argument("must be [x, y, theta_deg]");
            auto& p = field(c);
            p.x = n[0].as<double>();
            p.y = n[1].as<double>();
            p.theta = Radians(n[2].as<double>());
          },
          [field](const RobotConfig& c) {
            const auto& p = field(c);
            return "[" + ShortestText(p.x) + ", " + ShortestText(p.y) + ", " + Degrees(p.theta) + "]";
          }};
}

// A name from a closed list: parse throws std::invalid_argument for other names.
template <typename F, typename Parse, typename Name>
RobotConfigKey Choice(const char* section, const char* key, F field, Parse parse, Name name,
                      const char* comment) {
  return {section, key, comment,
          [field, parse, section, key](RobotConfig& c, const YAML::Node& n) {
            const std::string v = n.as<std::string>();
            try {
              field(c) = parse(v);
            } catch (const std::invalid_argument& e) {
              throw std::invalid_argument(std::string(section) + "." + key + " = " + v + " is not valid (" +
                                          e.what() + ")");
            }
          },
          [field, name](const RobotConfig& c) { return std::string(name(field(c))); }};
}

hog::PyramidInterpolation ParseInterpolation(const std::string& s) {
  if (s == "linear") return hog::PyramidInterpolation::kLinear;
  if (s == "area") return hog::PyramidInterpolation::kAreaWhenShrinking;
  throw std::invalid_argument("expected linear or area");
}
std::string InterpolationName(hog::PyramidInterpolation i) {
  return i == hog::PyramidInterpolation::kLinear ? "linear" : "area";
}
vision::BoxConvention ParseBox(const std::string& s) {
  if (s == "window") return vision::BoxConvention::kWindow;
  if (s == "person") return vision::BoxConvention::kPersonInWindow;
  throw std::invalid_argument("expected window or person");
}
std::string BoxName(vision::BoxConvention b) { return b == vision::BoxConvention::kWindow ? "window" : "person"; }
vision::NmsMethod ParseNms(const std::string& s) {
  if (s == "greedy") return vision::NmsMethod::kGreedyIoU;
  if (s == "opencv") return vision::NmsMethod::kOpenCvGrouping;
  if (s == "none") return vision::NmsMethod::kNone;
  throw std::invalid_argument("expected greedy, opencv or none");
}
std::string NmsName(vision::NmsMethod m) {
  switch (m) {
    case vision::NmsMethod::kGreedyIoU: return "greedy";
    case vision::NmsMethod::kOpenCvGrouping: return "opencv";
    case vision::NmsMethod::kNone: return "none";
  }
  return "greedy";
}

std::string RuleName(pointing::PointingRule r) { return pointing::ToString(r); }
std::string ColumnModelName(pointing::ColumnModel m) { return pointing::ToString(m); }
std::string TargetChoiceName(pointing::TargetChoice c) { return pointing::ToString(c); }

std::vector<RobotConfigKey> MakeKeys() {
  using C = RobotConfig;
  std::vector<RobotConfigKey> k;
  // laser
  k.push_back(Field("laser", "source", [](auto& c) -> auto& { return c.laser_source; },
                    "simulator | log | hokuyo"));
  k.push_back(Choice("laser", "scenario", [](auto& c) -> auto& { return c.simulator.scenario; },
                     datasets::ParseScenarioKind, datasets::ScenarioName,
                     "static | moving | crowded | loop (simulator)"));
  k.push_back(Field("laser", "seed", [](auto& c) -> auto& { return c.simulator.seed; }, "simulator seed"));
  k.push_back(Field("laser", "duration_s", [](auto& c) -> auto& { return c.simulator.duration_s; },
                    "laser time to run [s]; 0: the scenario's own (hokuyo: no limit)"));
  k.push_back(Field("laser", "log", [](auto& c) -> auto& { return c.log; },
                    "source log: FLASER, ROBOTLASER1, CMU, gzip, ROS1 bag"));
  k.push_back(Field("laser", "topic", [](auto& c) -> auto& { return c.log_read.ros_topic; },
                    "a ROS bag's sensor_msgs/LaserScan topic (empty: its only one)"));
  k.push_back(Field("laser", "device", [](auto& c) -> auto& { return c.hokuyo.device; },
                    "source hokuyo: a UTM-30LX (SCIP 2.0), e.g. /dev/ttyACM0 or `lookout laser-emulator`"));
  k.push_back(Mount("laser", "mount", [](auto& c) -> auto& { return c.log_read.mount; },
                    "[x, y, theta] of the laser in the robot frame [m, m, deg] (hokuyo, bags, FLASER)"));
  k.push_back(Field("laser", "timeout_ms", [](auto& c) -> auto& { return c.hokuyo.timeout_ms; },
                    "hokuyo: longest wait for one scan [ms]"));
  k.push_back(Field("laser", "max_silence_s", [](auto& c) -> auto& { return c.live.max_silence_s; },
                    "hokuyo: the run ends after this long without a scan [s]"));
  k.push_back(Field("laser", "rate_hz", [](auto& c) -> auto& { return c.simulator.laser.rate_hz; },
                    "scan rate [Hz] (simulator; a log's replay)"));
  k.push_back(Field("laser", "resolution_m", [](auto& c) -> auto& { return c.grid.grid.resolution_m; },
                    "runtime grid cell [m] (the paper's 1 cm is lookout track's default)"));
  k.push_back(Field("laser", "neighbour_radius", [](auto& c) -> auto& { return c.grid.objects.static_neighbour_radius; },
                    "static-neighbour filter [cells]"));
  k.push_back(Field("laser", "track_gate_m", [](auto& c) -> auto& { return c.grid.objects.track_gate_m; },
                    "hysteresis gate of the moving objects [m]"));
  k.push_back(Field("laser", "scan_matching", [](auto& c) -> auto& { return c.grid.scan_matching; },
                    "correct each scan's odometry pose against the map before the grid (false: the poses as given)"));
  k.push_back(Field("laser", "track_motion", [](auto& c) -> auto& { return c.grid.evidence.require_track_motion; },
                    "report only objects whose track moved consistently (false: every moving cluster)"));
  k.push_back(Field("laser", "blob_min_cells", [](auto& c) -> auto& { return c.grid.objects.blob_min_cells; },
                    "far walkers on a few returns standing out of the scan: smallest such cluster reported [cells] (0: off)"));
  k.push_back(Field("laser", "recede_max_m", [](auto& c) -> auto& { return c.grid.objects.recede_max_m; },
                    "with blobs: a far blob's return is moving when its beam crossed free a cell hit this close in front of it [m] (0: off)"));
  k.push_back(Field("laser", "merge_distance_m", [](auto& c) -> auto& { return c.grid.evidence.merge_distance_m; },
                    "objects whose extents are this close are one target (a person's two legs, docs/POINTING.md \"Session 19\") [m] (0: off)"));
  k.push_back(Field("laser", "merge_max_extent_m", [](auto& c) -> auto& { return c.grid.evidence.merge_max_extent_m; },
                    "... when the merged object is at most this long [m]"));
  k.push_back(Field("laser", "coast_report_s", [](auto& c) -> auto& { return c.grid.evidence.coast_report_s; },
                    "a moving track no object took is still reported this long after its last measurement while the scan has returns on its prediction in cells seen free moments ago [s] (0: off)"));
  k.push_back(Field("laser", "coast_min_returns", [](auto& c) -> auto& { return c.grid.evidence.coast_min_returns; },
                    "... at least this many returns [beams]"));
  k.push_back(Field("laser", "match_min_translation_m", [](auto& c) -> auto& { return c.grid.matcher.min_translation_m; },
                    "scan matching: match once odometry moved this far (0 with match_min_rotation_deg 0: every scan, a log without odometry) [m]"));
  k.push_back(Field("laser", "match_min_rotation_deg", [](auto& c) -> auto& { return c.grid.matcher.min_rotation_deg; },
                    "scan matching: ... or turned this much [deg]"));
  k.push_back(Field("laser", "match_predict_motion", [](auto& c) -> auto& { return c.grid.matcher.predict_unexplained_motion; },
                    "scan matching: seed each search with the last matches' motion odometry did not explain (true for a laser without odometry, with match_min_translation_m 0 and match_min_rotation_deg 0)"));
  k.push_back({"laser", "self_boxes",
               "the robot's own body in the laser frame, [[x0, y0, x1, y1], ...] (x ahead, y left): returns inside are dropped (lookout track --estimate-self-mask finds them) [m]",
               [](RobotConfig& c, const YAML::Node& n) {
                 if (!n.IsSequence()) throw std::invalid_argument("must be a list of [x0, y0, x1, y1]");
                 std::vector<grid::LaserBox> boxes;
                 for (size_t i = 0; i < n.size(); ++i) {
                   const YAML::Node& b = n[i];
                   if (!b.IsSequence() || b.size() != 4)
                     throw std::invalid_argument("laser.self_boxes[" + std::to_string(i) + "] must be [x0, y0, x1, y1]");
                   boxes.push_back({b[0].as<double>(), b[1].as<double>(), b[2].as<double>(), b[3].as<double>()});
                 }
                 grid::SelfFilterOptions o;
                 o.boxes = boxes;
                 o.Validate();
                 c.grid.self_filter = o;
               },
               [](const RobotConfig& c) { return grid::LaserBoxesFlow(c.grid.self_filter.boxes); }});
  k.push_back(Field("laser", "leg_model", [](auto& c) -> auto& { return c.leg_model; },
                    "leg classifier (.lkleg, e.g. models/legs_v1.lkleg): each object's person_score (empty: off)"));
  k.push_back(Field("laser", "legs", [](auto& c) -> auto& { return c.grid.legs.add_legs; },
                    "with leg_model: also report leg-like segments near moving people (the stance leg) as objects"));
  // camera
  k.push_back(Field("camera", "source", [](auto& c) -> auto& { return c.camera_source; },
                    "simulated | video | index | none"));
  k.push_back(Field("camera", "video", [](auto& c) -> auto& { return c.video; },
                    "source video: a file, e.g. /usr/share/doc/opencv-doc/examples/data/vtest.avi"));
  k.push_back(Field("camera", "index", [](auto& c) -> auto& { return c.camera_index; }, "source index: the camera's number"));
  k.push_back(Field("camera", "people_crops", [](auto& c) -> auto& { return c.people_crops; },
                    "simulated: person crop list, e.g. ../shared/datasets/inria-person/pos_val.lst"));
  k.push_back(Field("camera", "width", [](auto& c) -> auto& { return c.camera.width; }, "image width [px]"));
  k.push_back(Field("camera", "height", [](auto& c) -> auto& { return c.camera.height; }, "image height [px]"));
  k.push_back(Angle("camera", "fov_deg", [](auto& c) -> auto& { return c.camera.fov_rad; },
                    "horizontal field of view [deg]"));
  // detector
  k.push_back(Field("detector", "model", [](auto& c) -> auto& { return c.detector_model; },
                    "cascade model (.lkm); empty: the shipped models/inria_scene15_weighted_h992.lkm"));
  k.push_back(Field("detector", "bundle", [](auto& c) -> auto& { return c.detector_bundle; },
                    "instead of the model: a bundle (lookout export): its model, and its settings replace the bundled keys"));
  k.push_back(Field("detector", "peer", [](auto& c) -> auto& { return c.detector_peer; },
                    "instead of the model: opencv-default | dt-svm | none (no detector)"));
  k.push_back(Field("detector", "scale_step", [](auto& c) -> auto& { return c.detector.scale_step; }, "pyramid scale step"));
  k.push_back(Field("detector", "stride", [](auto& c) -> auto& { return c.detector.stride; },
                    "window stride [px] (a multiple of the cell size)"));
  k.push_back(Field("detector", "first_scale", [](auto& c) -> auto& { return c.detector.first_scale; },
                    "factor of the first pyramid level (> 1 upsamples; with min_height_px 0)"));
  k.push_back(Field("detector", "min_height_px", [](auto& c) -> auto& { return c.detector.min_object_height; },
                    "smallest person height [px] (0: first_scale gives the first level)"));
  k.push_back(Field("detector", "max_height_px", [](auto& c) -> auto& { return c.detector.max_object_height; },
                    "largest person height [px] (0: any)"));
  k.push_back(Field("detector", "max_levels", [](auto& c) -> auto& { return c.detector.max_levels; }, "pyramid levels at most"));
  k.push_back(Field("detector", "pad_px", [](auto& c) -> auto& { return c.detector.pad_px; },
                    "replicated border on every side [px]: windows may cross the image's edge (0: none)"));
  k.push_back(Field("detector", "approximate_levels", [](auto& c) -> auto& { return c.detector.approximate_levels; },
                    "approximated pyramid: levels resampled after each exact one (0: exact)"));
  k.push_back(Choice("detector", "interpolation", [](auto& c) -> auto& { return c.detector.interpolation; },
                     ParseInterpolation, InterpolationName, "pyramid levels: linear | area (INTER_AREA when shrinking)"));
  k.push_back(Field("detector", "max_candidates", [](auto& c) -> auto& { return c.detector.max_candidates; },
                    "only the best this many windows go to NMS (0: all)"));
  k.push_back(Choice("detector", "box", [](auto& c) -> auto& { return c.detector.box; }, ParseBox, BoxName,
                     "reported box: window | person (INRIA H96 person in the window)"));
  k.push_back(Field("detector", "box_height_fraction", [](auto& c) -> auto& { return c.detector.box_height_fraction; },
                    "box person: the person's share of the window height"));
  k.push_back(Field("detector", "box_aspect", [](auto& c) -> auto& { return c.detector.box_aspect; },
                    "box person: width / height of the person box"));
  k.push_back(Choice("detector", "nms", [](auto& c) -> auto& { return c.detector.nms.method; }, ParseNms, NmsName,
                     "greedy | opencv | none"));
  k.push_back(Field("detector", "nms_iou", [](auto& c) -> auto& { return c.detector.nms.iou_threshold; },
                    "greedy NMS: suppress above this IoU"));
  k.push_back(Field("detector", "nms_min_overlap", [](auto& c) -> auto& { return c.detector.nms.min_overlap_threshold; },
                    "greedy NMS: also suppress above this intersection over the smaller box (0: off)"));
  k.push_back(Field("detector", "nms_group_threshold", [](auto& c) -> auto& { return c.detector.nms.group_threshold; },
                    "opencv NMS: minimum neighbours of a group"));
  k.push_back(Field("detector", "nms_group_eps", [](auto& c) -> auto& { return c.detector.nms.group_eps; },
                    "opencv NMS: relative difference of similar boxes"));
  // ptu
  k.push_back(Field("ptu", "device", [](auto& c) -> auto& { return c.ptu.device; },
                    "emulator, or a serial device, e.g. /dev/ttyUSB0"));
  k.push_back(Field("ptu", "timeout_ms", [](auto& c) -> auto& { return c.ptu.timeout_ms; }, "per reply [ms]"));
  k.push_back(Field("ptu", "reconnect_interval_ms", [](auto& c) -> auto& { return c.ptu.reconnect_interval_ms; },
                    "between reconnection tries [ms]"));
  k.push_back(Field("ptu", "resolution_arcsec", [](auto& c) -> auto& { return c.ptu.resolution_arcsec; },
                    "angle of one step [arcsec] (PR)"));
  k.push_back(Field("ptu", "speed_steps", [](auto& c) -> auto& { return c.ptu.pan_speed_steps; }, "pan speed [steps/s] (PS)"));
  k.push_back(Field("ptu", "acceleration_steps", [](auto& c) -> auto& { return c.ptu.pan_acceleration_steps; },
                    "pan acceleration [steps/s^2] (PA)"));
  k.push_back(Field("ptu", "base_speed_steps", [](auto& c) -> auto& { return c.ptu.pan_base_speed_steps; },
                    "pan base speed [steps/s] (PB, the D46's default; 0: leave the unit's)"));
  k.push_back(Field("ptu", "query_limits", [](auto& c) -> auto& { return c.ptu.query_limits; },
                    "read the pan limits from the unit (PN/PX) on connect (false: the two keys below)"));
  k.push_back(Field("ptu", "pan_min_steps", [](auto& c) -> auto& { return c.ptu.pan_min_steps; },
                    "pan limit [steps] (query_limits false)"));
  k.push_back(Field("ptu", "pan_max_steps", [](auto& c) -> auto& { return c.ptu.pan_max_steps; },
                    "pan limit [steps] (query_limits false)"));
  k.push_back(Field("ptu", "pan_direction", [](auto& c) -> auto& { return c.ptu.pan_direction; },
                    "+1: positive steps turn counter-clockwise; -1: clockwise"));
  // pointing
  k.push_back(Choice("pointing", "rule", [](auto& c) -> auto& { return c.runtime.planner.rule; },
                     pointing::ParsePointingRule, RuleName, "paper | predictive"));
  k.push_back(Choice("pointing", "column_model", [](auto& c) -> auto& { return c.runtime.camera.column_model; },
                     pointing::ParseColumnModel, ColumnModelName, "linear | pinhole"));
  k.push_back(Field("pointing", "th_u_px", [](auto& c) -> auto& { return c.runtime.th_u_px; }, "fusion threshold Th_u [px]"));
  k.push_back(Field("pointing", "roi_detection", [](auto& c) -> auto& { return c.runtime.roi_detection; },
                    "search only the laser-guided strip (false: whole frames)"));
  k.push_back(Mount("pointing", "mount", [](auto& c) -> auto& { return c.runtime.camera.mount; },
                    "[x, y, theta] of the PTU in the robot frame [m, m, deg]"));
  k.push_back(Field("pointing", "deadband_fraction", [](auto& c) -> auto& { return c.runtime.planner.deadband_fraction; },
                    "predictive: re-aim beyond this fraction of FOV/2"));
  k.push_back(Field("pointing", "target_max_coast_s", [](auto& c) -> auto& { return c.runtime.target_max_coast_s; },
                    "a track unmeasured longer is no target [s]"));
  k.push_back(Field("pointing", "target_min_speed_mps", [](auto& c) -> auto& { return c.runtime.target_min_speed_mps; },
                    "slower tracks are no target [m/s]"));
  k.push_back(Field("pointing", "target_min_span_s", [](auto& c) -> auto& { return c.runtime.target_speed_min_span_s; },
                    "a new track must have moved this long to become the target [s]"));
  k.push_back(Field("pointing", "target_switch_margin_m", [](auto& c) -> auto& { return c.runtime.target_switch_margin_m; },
                    "keep the target unless another is nearer by more [m]"));
  k.push_back(Field("pointing", "target_heir_gate_m", [](auto& c) -> auto& { return c.runtime.target_heir_gate_m; },
                    "a new track this close to where a lost candidate was is that walker [m]; 0: off"));
  k.push_back(Choice("pointing", "target_choice", [](auto& c) -> auto& { return c.runtime.target_choice; },
                     pointing::ParseTargetChoice, TargetChoiceName,
                     "nearest | person: the nearest person-like track (laser.leg_model), else the nearest"));
  k.push_back(Field("pointing", "target_min_person_score", [](auto& c) -> auto& { return c.runtime.target_min_person_score; },
                    "person: a track's person score must reach this (0: legs_v1's decision threshold)"));
  k.push_back(Field("pointing", "target_person_memory_s", [](auto& c) -> auto& { return c.runtime.target_person_memory_s; },
                    "person: a track's score is its best over this recent past [s]"));
  k.push_back(Field("pointing", "anticipation_s", [](auto& c) -> auto& { return c.runtime.anticipation_s; },
                    "predictive: frame the track predicted nearest this far ahead [s]; 0: off"));
  k.push_back({"pointing", "walker_memory_s",
               "remember walkers lost at the laser's view edge this long [s]; 0: off",
               [](C& c, const YAML::Node& n) {
                 const double s = n.as<double>();
                 if (!(s >= 0)) throw std::invalid_argument(ShortestText(s) + " is not valid (must be >= 0)");
                 c.runtime.walker_memory = s > 0;
                 if (s > 0) c.runtime.memory.hold_s = s;
               },
               [](const C& c) { return c.runtime.walker_memory ? ShortestText(c.runtime.memory.hold_s) : std::string("0"); }});
  k.push_back(Field("pointing", "leave_for_next", [](auto& c) -> auto& { return c.runtime.leave_for_next; },
                    "predictive: leave the target for a firm coming one when both do not fit"));
  // output
  k.push_back(Field("output", "jsonl", [](auto& c) -> auto& { return c.json; }, "per-cycle JSON lines (FILE)"));
  k.push_back(Field("output", "json", [](auto& c) -> auto& { return c.json; }, "old spelling of output.jsonl"));
  k.back().deprecated = true;
  k.push_back(Field("output", "summary", [](auto& c) -> auto& { return c.summary; }, "the summary, one JSON document (FILE)"));
  k.push_back(Field("output", "render", [](auto& c) -> auto& { return c.render; }, "folder of side-by-side PNG renders (DIR)"));
  k.push_back(Field("output", "render_every", [](auto& c) -> auto& { return c.render_every; },
                    "render every Nth camera frame [frames]"));
  // The settings a model is evaluated with (RobotConfigKey::bundled).
  for (auto& key : k) {
    const std::string id = key.section + "." + key.key;
    // The target choice goes with laser.leg_model, a file of the site (not in a bundle);
    // bundles written before these keys still load.
    const bool person_choice = id == "pointing.target_choice" || id == "pointing.target_min_person_score" ||
                               id == "pointing.target_person_memory_s";
    key.bundled = (key.section == "pointing" && !person_choice) ||
                  (key.section == "detector" && key.key != "model" && key.key != "bundle" && key.key != "peer") ||
                  id == "laser.resolution_m" || id == "laser.neighbour_radius" || id == "laser.track_gate_m" ||
                  id == "laser.scan_matching" || id == "laser.track_motion" ||
                  id == "camera.width" || id == "camera.height" || id == "camera.fov_deg" ||
                  (key.section == "ptu" && key.key != "device" && key.key != "timeout_ms" &&
                   key.key != "reconnect_interval_ms");
  }
  return k;
}

}  // namespace

GridLaserSourceOptions RuntimeGrid() {
  GridLaserSourceOptions o;
  o.grid.resolution_m = 0.03;
  o.objects.static_neighbour_radius = 1;
  o.objects.track_gate_m = 0.25;
  // A person's two leg objects are one target. On the CMU logs with walkers the camera
  // switched targets 30-50 % less often and stayed on a walker as often or more. The paper's
  // two scenarios did not change; crowded lost up to 0.009 of its identified fraction
  // (docs/POINTING.md, "Session 19"). `lookout track` keeps legs apart: its leg protocol
  // scores legs.
  o.evidence.merge_distance_m = 0.4;
  o.evidence.merge_max_extent_m = 0.5;
  return o;
}

devices::PtuDriverOptions EmulatedPtu() {
  devices::PtuDriverOptions o;
  o.device = "emulator";
  return o;
}

vision::DetectorOptions RuntimeDetector() {
  vision::DetectorOptions o;
  o.scale_step = 1.1;
  o.min_object_height = 0;
  o.first_scale = 1.3;
  o.interpolation = hog::PyramidInterpolation::kAreaWhenShrinking;
  o.max_candidates = 5000;
  o.box = vision::BoxConvention::kPersonInWindow;
  return o;
}

std::filesystem::path ShippedRuntimeModel() { return scoring::FindShippedModel(kRuntimeModelFile); }

RobotConfig SimulatedRobot(const std::string& scenario) {
  RobotConfig c;
  c.laser_source = "simulator";
  c.simulator.scenario = datasets::ParseScenarioKind(scenario);
  c.camera_source = "simulated";
  c.ptu.device = "emulator";
  return c;
}

const std::vector<RobotConfigKey>& RobotConfigKeys() {
  static const std::vector<RobotConfigKey> keys = MakeKeys();
  return keys;
}

void RobotConfig::Validate() const {
  auto bad = [](const std::string& f, const std::string& v) {
    throw std::invalid_argument("robot config: " + f + " = " + v + " is not valid");
  };
  const auto num = [](double v) { return ShortestText(v); };
  if (laser_source != "simulator" && laser_source != "log" && laser_source != "hokuyo")
    bad("laser.source", laser_source + " (expected simulator, log or hokuyo)");
  if (laser_source == "log" && log.empty()) bad("laser.log", "''");
  if (laser_source == "hokuyo" && hokuyo.device.empty()) bad("laser.device", "''");
  if (hokuyo.timeout_ms < 1) bad("laser.timeout_ms", std::to_string(hokuyo.timeout_ms));
  if (!(live.max_silence_s > 0)) bad("laser.max_silence_s", num(live.max_silence_s));
  if (!(simulator.laser.rate_hz > 0)) bad("laser.rate_hz", num(simulator.laser.rate_hz));
  if (!(simulator.duration_s >= 0)) bad("laser.duration_s", num(simulator.duration_s));
  if (!(grid.grid.resolution_m >= 0.005 && grid.grid.resolution_m <= 0.2))
    bad("laser.resolution_m", num(grid.grid.resolution_m) + " (must be in [0.005, 0.2])");
  if (grid.objects.static_neighbour_radius < 0)
    bad("laser.neighbour_radius", std::to_string(grid.objects.static_neighbour_radius));
  if (!(grid.objects.track_gate_m >= 0)) bad("laser.track_gate_m", num(grid.objects.track_gate_m));
  if (!(grid.evidence.merge_distance_m >= 0 && std::isfinite(grid.evidence.merge_distance_m)))
    bad("laser.merge_distance_m", num(grid.evidence.merge_distance_m) + " (must be >= 0)");
  if (!(grid.evidence.merge_max_extent_m > 0 && std::isfinite(grid.evidence.merge_max_extent_m)))
    bad("laser.merge_max_extent_m", num(grid.evidence.merge_max_extent_m) + " (must be > 0)");
  if (!(grid.evidence.coast_report_s >= 0 && std::isfinite(grid.evidence.coast_report_s)))
    bad("laser.coast_report_s", num(grid.evidence.coast_report_s) + " (must be >= 0)");
  if (grid.evidence.coast_min_returns < 1)
    bad("laser.coast_min_returns", std::to_string(grid.evidence.coast_min_returns) + " (must be >= 1)");
  if (camera_source != "simulated" && camera_source != "video" && camera_source != "index" &&
      camera_source != "none")
    bad("camera.source", camera_source);
  if (camera_source == "simulated" && laser_source != "simulator")
    bad("camera.source", "simulated (needs laser.source: simulator)");
  if (camera_source == "video" && video.empty()) bad("camera.video", "''");
  if (camera.width < 16) bad("camera.width", std::to_string(camera.width));
  if (camera.height < 16) bad("camera.height", std::to_string(camera.height));
  if (!(camera.fov_rad > 0 && camera.fov_rad < Radians(170))) bad("camera.fov_deg", Degrees(camera.fov_rad));
  if (!detector_peer.empty() && detector_peer != "opencv-default" && detector_peer != "dt-svm" &&
      detector_peer != "none")
    bad("detector.peer", detector_peer);
  if (!detector_model.empty() + !detector_bundle.empty() + !detector_peer.empty() > 1)
    bad("detector.model, detector.bundle, detector.peer", "(give at most one)");
  {
    // The HOG options come with the model; the default window and cell show every other
    // mistake here, at the boundary (the detector checks the stride against its model's).
    const std::map<std::string, std::string> keys = {
        {"scale_step", "scale_step"}, {"stride", "stride"}, {"min_object_height", "min_height_px"},
        {"max_object_height", "max_height_px"}, {"first_scale", "first_scale"}, {"max_levels", "max_levels"},
        {"pad_px", "pad_px"}, {"approximate_levels", "approximate_levels"},
        {"max_candidates", "max_candidates"}, {"box_height_fraction", "box_height_fraction"},
        {"box_aspect", "box_aspect"}, {"iou_threshold", "nms_iou"}, {"min_overlap_threshold", "nms_min_overlap"}, {"group_threshold", "nms_group_threshold"},
        {"group_eps", "nms_group_eps"}};
    try {
      detector.Validate(hog::HogOptions{});
    } catch (const std::invalid_argument& e) {
      // "detector option FIELD = ..." / "NMS option FIELD = ...": the key of FIELD.
      const std::string what = e.what();
      const size_t at = what.find("option ");
      std::string key = "detector";
      if (at != std::string::npos) {
        const std::string field = what.substr(at + 7, what.find(' ', at + 7) - at - 7);
        if (const auto it = keys.find(field); it != keys.end()) key = "detector." + it->second;
      }
      throw std::invalid_argument("robot config: " + key + ": " + what);
    }
  }
  if (ptu.device.empty()) bad("ptu.device", "''");
  if (ptu.timeout_ms < 1) bad("ptu.timeout_ms", std::to_string(ptu.timeout_ms));
  if (!(ptu.resolution_arcsec > 0)) bad("ptu.resolution_arcsec", num(ptu.resolution_arcsec));
  if (!(ptu.pan_speed_steps > 0)) bad("ptu.speed_steps", num(ptu.pan_speed_steps));
  if (!(ptu.pan_acceleration_steps > 0)) bad("ptu.acceleration_steps", num(ptu.pan_acceleration_steps));
  if (!(ptu.pan_base_speed_steps >= 0 && ptu.pan_base_speed_steps <= ptu.pan_speed_steps))
    bad("ptu.base_speed_steps", num(ptu.pan_base_speed_steps) + " (must be in [0, speed_steps])");
  if (ptu.pan_direction != 1 && ptu.pan_direction != -1) bad("ptu.pan_direction", std::to_string(ptu.pan_direction) + " (must be 1 or -1)");
  if (ptu.pan_min_steps > 0 || ptu.pan_max_steps < 0)
    bad("ptu.pan_min_steps, ptu.pan_max_steps",
        std::to_string(ptu.pan_min_steps) + ", " + std::to_string(ptu.pan_max_steps) + " (must be <= 0 and >= 0)");
  const auto& r = runtime;
  if (!(r.th_u_px > 0)) bad("pointing.th_u_px", num(r.th_u_px));
  if (!(r.planner.deadband_fraction >= 0 && r.planner.deadband_fraction < 1))
    bad("pointing.deadband_fraction", num(r.planner.deadband_fraction));
  if (!(r.target_max_coast_s >= 0)) bad("pointing.target_max_coast_s", num(r.target_max_coast_s));
  if (!(r.target_min_speed_mps >= 0)) bad("pointing.target_min_speed_mps", num(r.target_min_speed_mps));
  if (!(r.anticipation_s >= 0)) bad("pointing.anticipation_s", num(r.anticipation_s));
  if (!(r.target_speed_min_span_s >= 0)) bad("pointing.target_min_span_s", num(r.target_speed_min_span_s));
  if (r.walker_memory && !(r.memory.hold_s > 0)) bad("pointing.walker_memory_s", num(r.memory.hold_s));
  if (!(r.target_switch_margin_m >= 0)) bad("pointing.target_switch_margin_m", num(r.target_switch_margin_m));
  if (!(r.target_heir_gate_m >= 0)) bad("pointing.target_heir_gate_m", num(r.target_heir_gate_m));
  if (!std::isfinite(r.target_min_person_score))
    bad("pointing.target_min_person_score", num(r.target_min_person_score) + " (must be finite)");
  if (!(r.target_person_memory_s >= 0) || !std::isfinite(r.target_person_memory_s))
    bad("pointing.target_person_memory_s", num(r.target_person_memory_s) + " (must be >= 0)");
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
  const auto& keys = RobotConfigKeys();
  for (const auto& section : root) {
    const std::string s = section.first.as<std::string>();
    if (std::find(std::begin(kSections), std::end(kSections), s) == std::end(kSections))
      Fail(name, section.first, "unknown key '" + s + "'");
    if (section.second.IsNull()) continue;
    if (!section.second.IsMap()) Fail(name, section.second, "'" + s + "' must be a map");
    for (const auto& kv : section.second) {
      const std::string k = kv.first.as<std::string>();
      const auto it = std::find_if(keys.begin(), keys.end(),
                                   [&](const RobotConfigKey& b) { return b.section == s && b.key == k; });
      if (it == keys.end()) Fail(name, kv.first, "unknown key '" + s + "." + k + "'");
      try {
        it->read(c, kv.second);
      } catch (const YAML::Exception&) {
        Fail(name, kv.second, "'" + s + "." + k + "' has a value of the wrong type");
      } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        Fail(name, kv.second, what.rfind(s + "." + k + " ", 0) == 0 ? what : "'" + s + "." + k + "': " + what);
      }
    }
  }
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

std::string DumpRobotConfig(const RobotConfig& config) {
  std::string out =
      "# lookout run --config FILE: the robot's configuration (detail: tools/run/robot_config.h,\n"
      "# docs/POINTING.md). Every key is optional; an unknown key is an error naming it and its\n"
      "# line. Angles in degrees. This file is `lookout run --print-config`: the defaults, which\n"
      "# live in the components' options structs (a test keeps the two equal).\n";
  std::string section;
  for (const auto& k : RobotConfigKeys()) {
    if (k.deprecated) continue;
    if (k.section != section) {
      section = k.section;
      out += section + ":\n";
    }
    std::string line = "  " + k.key + ": " + k.write(config);
    if (line.size() < 34) line.resize(34, ' ');
    else line += " ";
    out += line + "# " + k.comment + "\n";
  }
  return out;
}

}  // namespace lookout::run
