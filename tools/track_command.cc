// `lookout track`: replays a laser log through the occupancy grid and the moving-object
// detector (detect/grid), optionally scores against ground truth and renders frames.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>

#include "common/atomic_file.h"
#include "common/image_file.h"
#include "common/output_stream.h"
#include "common/shortest_number.h"
#include "datasets/laser_ground_truth.h"
#include "datasets/laser_log_reader.h"
#include "datasets/laser_static_map.h"
#include "datasets/laser_track_metrics.h"
#include "datasets/pose_jitter.h"
#include "datasets/truth_speed.h"
#include "detect/grid/grid_renderer.h"
#include "detect/grid/leg_classifier.h"
#include "detect/grid/laser_pipeline.h"
#include "detect/grid/moving_object_detector.h"
#include "detect/grid/occupancy_grid.h"
#include "tools/command.h"
#include "tools/interrupt.h"

namespace {

std::vector<double> ParseList(const std::string& flag, const std::string& text, size_t n) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw lookout::tools::UsageError("--" + flag + " '" + text + "': not a number: '" + part + "'");
    }
  }
  if (v.size() != n)
    throw lookout::tools::UsageError("--" + flag + " '" + text + "': expected " + std::to_string(n) +
                                     " comma-separated numbers");
  return v;
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

LOOKOUT_COMMAND(Track, "track", "replay a laser log: moving objects, metrics, renders") {
  namespace po = lookout::tools::po;
  namespace ds = lookout::datasets;
  namespace lg = lookout::grid;
  std::string log_path, gt_path, json_path, render_dir, objects_path, video_path, roi_text, origin_text,
      mount_text, candidates = "hit", static_rule = "either", leg_model_path;
  lg::OccupancyGridOptions g;
  lg::MovingObjectOptions m;
  ds::TrackScoreOptions score;
  ds::LaserLogReadOptions read;
  lg::PersonLegOptions legs;
  int render_every = 10;
  bool scan_matching = lg::LaserPipelineOptions{}.scan_matching;
  lg::ObjectEvidenceOptions evidence;
  lg::ObjectTrackerOptions tracker;
  lg::ScanMatcherOptions matcher;
  std::vector<std::string> self_box_texts;
  bool estimate_self_mask = false;
  double render_size = 20.0, render_mpp = 0.04, static_radius = 0.15;
  double gt_min_speed = 0.0;  // 0: every labelled object is scored
  ds::PoseJitterOptions jitter;
  double heading_jitter_deg = 0.0;
  ds::TruthSpeedOptions truth_speed;
  po::options_description opts("options");
  opts.add_options()
      ("log", po::value(&log_path)->required(), "FILE: laser log (FLASER, ROBOTLASER1 or CMU, gzip ok; or a ROS1 bag: sensor_msgs/LaserScan, poses from nav_msgs/Odometry or /tf, the mount from /tf_static)")
      ("topic", po::value(&read.ros_topic), "ROS bag: the LaserScan topic (default: the bag's only one)")
      ("pose-source", lookout::tools::Defaulted(&read.ros_pose), "ROS bag: robot poses from auto | odom (nav_msgs/Odometry) | tf (odom -> base_link) | none (the origin)")
      ("odom-topic", po::value(&read.ros_odom_topic), "ROS bag: the nav_msgs/Odometry topic (default: the bag's only one)")
      ("gt", po::value(&gt_path), "FILE: ground-truth CSV (scan_index, x_odom,y_odom or x_laser,y_laser)")
      ("json", po::value(&json_path), "FILE: write the metrics as one JSON document ('-': stdout)")
      ("jsonl", po::value(&objects_path), "FILE: write per-scan moving objects as JSON lines, scan by scan ('-': stdout)")
      ("render", po::value(&render_dir), "DIR: write PNG frames of the grid into this folder")
      ("video", po::value(&video_path), "FILE: write the rendered frames as an MJPG .avi")
      ("render-every", lookout::tools::Defaulted(&render_every), "render every Nth scan [scans]")
      ("render-size", lookout::tools::Defaulted(&render_size), "rendered window side [m] (centred on the robot)")
      ("render-mpp", lookout::tools::Defaulted(&render_mpp), "rendered scale [m/px]")
      ("match-radius", lookout::tools::Defaulted(&score.match_radius_m), "match radius [m]")
      ("roi", po::value(&roi_text), "x0,y0,x1,y1: score only this region (global frame) [m]")
      ("max-range", lookout::tools::Defaulted(&score.max_range_m), "score only within this range of the laser [m] (0: all)")
      ("gt-group", lookout::tools::Defaulted(&score.group_truths_m), "score people, not legs: ground-truth points of a scan closer than this are one, at their mean [m] (0: off)")
      ("gt-min-speed", lookout::tools::Defaulted(&gt_min_speed), "score only labelled objects moving at least this fast (the CSV's speed_mps, else estimated from each id's labels over --gt-speed-window); objects on slower ones count neither way [m/s] (0: every one)")
      ("gt-speed-window", lookout::tools::Defaulted(&truth_speed.window_s), "--gt-min-speed without a speed_mps column: a label's speed is its id's net travel over this window [s]")
      ("gt-speed-link", lookout::tools::Defaulted(&truth_speed.link_m), "--gt-min-speed with ids that do not persist (leg_index): a scan's labels (grouped by --gt-group) continue the previous scan's nearest within this distance, each the other's nearest [m] (0: off)")
      ("pose-jitter", lookout::tools::Defaulted(&jitter.xy_m), "move each scan's poses by a seeded offset up to this along x and y, to see how much the figures move when nothing that matters changes [m] (0: off; docs/GRID.md)")
      ("heading-jitter", lookout::tools::Defaulted(&heading_jitter_deg), "... and its heading up to this [deg] (0: off)")
      ("jitter-seed", lookout::tools::Defaulted(&jitter.seed), "--pose-jitter / --heading-jitter: the offsets' seed")
      ("static-radius", lookout::tools::Defaulted(&static_radius), "an object this close to static structure counts as false [m]")
      ("self-box", po::value(&self_box_texts)->composing(), "x0,y0,x1,y1: the robot's own body in the laser frame (x ahead, y left); returns inside are dropped before the grid (repeat for more boxes) [m]")
      ("mount-deg", po::value(&mount_text), "x,y,theta: laser mount in the robot frame for FLASER logs and ROS bags (a bag's tf otherwise) [m, m, deg]")
      ("origin", po::value(&origin_text), "x0,y0: grid corner [m] (default: the first laser pose minus half the size)")
      ("width", lookout::tools::Defaulted(&g.width_m), "grid width [m]")
      ("height", lookout::tools::Defaulted(&g.height_m), "grid height [m]")
      ("resolution", lookout::tools::Defaulted(&g.resolution_m), "cell side [m]")
      ("p-occ", lookout::tools::Defaulted(&g.p_occ), "inverse sensor model, hit")
      ("p-free", lookout::tools::Defaulted(&g.p_free), "inverse sensor model, miss")
      ("p-min", lookout::tools::Defaulted(&g.p_min), "lower clamp (probability)")
      ("p-max", lookout::tools::Defaulted(&g.p_max), "upper clamp (probability)")
      ("clearing", lookout::tools::Defaulted(&g.no_return_clearing_m), "free ray length of no-return beams [m]")
      ("history", lookout::tools::Defaulted(&g.history_scans), "J: scans the counters remember (1-16) [scans]")
      ("ratio", lookout::tools::Defaulted(&m.ratio_n), "N of Eq. 3")
      ("candidates", lookout::tools::Defaulted(&candidates), "hit | all: candidate cells for Eq. 3")
      ("neighbour-radius", lookout::tools::Defaulted(&m.static_neighbour_radius), "static-neighbour filter radius [cells] (0: off)")
      ("static-min-p", lookout::tools::Defaulted(&m.static_min_probability), "OG a neighbour needs to count as static (0.5: SPEC literal)")
      ("static-rule", lookout::tools::Defaulted(&static_rule), "either | persistent | confident: what counts as a static neighbour (confident + --static-min-p 0.5: SPEC literal)")
      ("static-min-occupied", lookout::tools::Defaulted(&m.static_min_occupied), "persistent rule: scans (of J) a static neighbour was hit in [scans]")
      ("static-max-free", lookout::tools::Defaulted(&m.static_max_free), "free observations (of J) a static neighbour may have [scans] (-1: any, SPEC literal)")
      ("cluster-distance", lookout::tools::Defaulted(&m.cluster_distance_m), "clustering distance [m]")
      ("min-cells", lookout::tools::Defaulted(&m.min_cells), "smallest object [cells]")
      ("track-gate", lookout::tools::Defaulted(&m.track_gate_m), "hysteresis: keep smaller objects this close to one of the previous scan [m] (0: off)")
      ("track-min-cells", lookout::tools::Defaulted(&m.track_min_cells), "hysteresis: smallest object kept by the gate [cells]")
      ("continue-gate", lookout::tools::Defaulted(&m.continue_gate_m), "continuation: hit, non-static cells this close to an object's predicted position continue it [m] (0: off)")
      ("continue-max-scans", lookout::tools::Defaulted(&m.continue_max_scans), "continuation: most consecutive scans an object is continued without Eq. 3 [scans]")
      ("continue-min-free", lookout::tools::Defaulted(&m.continue_min_free), "continuation: free observations (of J) a continued cell needs [scans] (0: any)")
      ("continue-min-step", lookout::tools::Defaulted(&m.continue_min_step_m), "continuation: smallest per-scan displacement of an object that is continued [m] (0: any)")
      ("still-min-age", lookout::tools::Defaulted(&m.still_min_age), "an object must be tracked this long before the step rule applies [scans] (0: at once)")
      ("max-step", lookout::tools::Defaulted(&m.max_step_m), "largest predicted displacement per scan [m]")
      ("max-depth", lookout::tools::Defaulted(&m.max_depth_m), "line-of-sight test: a cluster deeper than this along the line of sight is a grazing surface [m] (0: off)")
      ("depth-ratio", lookout::tools::Defaulted(&m.depth_ratio), "line-of-sight test: ... and deeper than this times its width across it")
      ("lost-max-scans", lookout::tools::Defaulted(&m.lost_max_scans), "a moving object that nothing continues is remembered, unreported, this long [scans] (0: off)")
      ("lost-gate-growth", lookout::tools::Defaulted(&m.lost_gate_growth_m), "gates of a lost object grow by this per scan lost [m]")
      ("min-support", lookout::tools::Defaulted(&m.min_support_cells), "objects of fewer moving cells need this many non-static hit cells nearby to be reported [cells] (0: off)")
      ("max-incidence-deg", lookout::tools::Defaulted(&m.max_incidence_deg), "grazing hits: a cell hit only by beams this far from the surface normal is no moving-cell candidate [deg] (0: off)")
      ("incidence-window", lookout::tools::Defaulted(&m.incidence_window), "grazing hits: returns on each side the surface is fitted to [beams]")
      ("incidence-link", lookout::tools::Defaulted(&m.incidence_link), "grazing hits: consecutive returns this many beam spacings apart (at their range) are one surface")
      ("blob-min-cells", lookout::tools::Defaulted(&m.blob_min_cells), "blobs: a cluster under --min-cells is reported with this many cells when each holds a return of a blob of the scan [cells] (0: off)")
      ("blob-min-range", lookout::tools::Defaulted(&m.blob_min_range_m), "blobs: only clusters this far from the laser [m]")
      ("blob-static-radius", lookout::tools::Defaulted(&m.blob_static_radius_m), "blobs: no static occupied cell this close to any of the cluster's cells [m]")
      ("recede-max", lookout::tools::Defaulted(&m.recede_max_m), "receding blobs: a blob's return is moving when its beam crossed free a cell hit in the last J scans up to this far in front of it [m] (0: off)")
      ("recede-min", lookout::tools::Defaulted(&m.recede_min_m), "receding blobs: ... at least this far in front [m]")
      ("recede-min-range", lookout::tools::Defaulted(&m.recede_min_range_m), "receding blobs: only returns this far from the laser [m]")
      ("recede-max-step", lookout::tools::Defaulted(&m.recede_max_step_m), "receding blobs: only after a laser step of at most this since the previous scan [m]")
      ("recede-max-turn", lookout::tools::Defaulted(&m.recede_max_turn_rad), "receding blobs: ... and a turn of at most this [rad]")
      ("blob-confirm-scans", lookout::tools::Defaulted(&m.blob_confirm_scans), "blobs: scans in a row a blob cluster must be seen (within --track-gate) before it is reported [scans]")
      ("blob-link", lookout::tools::Defaulted(&m.blob_link_m), "blobs: returns this close are one run [m]")
      ("blob-max-width", lookout::tools::Defaulted(&m.blob_max_width_m), "blobs: widest run, end to end [m]")
      ("blob-min-jump", lookout::tools::Defaulted(&m.blob_min_jump_m), "blobs: the returns beside a run lie this much farther [m]")
      ("split-separation", lookout::tools::Defaulted(&m.split_min_separation_m), "divide a cluster between previous moving objects at least this far apart [m] (0: off)")
      ("leg-model", po::value(&leg_model_path), "FILE: leg classifier (.lkleg, lookout train-legs): score each object's person-likeness and, with --legs, report leg-like segments near moving people")
      ("leg-reach", lookout::tools::Defaulted(&legs.reach_m), "--legs: a leg-like segment this close to a moving object is reported [m]")
      ("leg-memory", lookout::tools::Defaulted(&legs.memory_s), "--legs: ... to a moving object of this recent past [s]")
      ("leg-same-object", lookout::tools::Defaulted(&legs.same_object_m), "a segment this close to an object's extent is on it [m]")
      ("leg-track-gate", lookout::tools::Defaulted(&legs.track_gate_m), "--legs: chains of segments: the next one this close [m] (0: no chains)")
      ("leg-track-max", lookout::tools::Defaulted(&legs.track_max_s), "--legs: a reported chain lasts at most this long after its start [s] (0: no limit)")
      ("leg-chain-score", lookout::tools::Defaulted(&legs.chain_score_offset), "--legs: a chain of segments continues on scores down to the model's threshold plus this (<= 0)")
      ("leg-min-travel", lookout::tools::Defaulted(&legs.min_travel_m), "--legs: a chain of leg-like segments this far from its start is a moving person [m] (0: off)")
      ("leg-structure-fraction", lookout::tools::Defaulted(&legs.structure_min_fraction), "--legs: a segment on bins hit in this fraction of the recent scans is structure, not reported anew (0: off)")
      ("leg-structure-memory", lookout::tools::Defaulted(&legs.structure_memory_s), "--legs: the recent past of that fraction (exponential) [s]")
      ("leg-travel-min-free", lookout::tools::Defaulted(&legs.travel_min_free_fraction), "--legs: fraction of a travelled chain's segment's returns in cells observed free in the last J scans (0: no test)")
      ("leg-min-free", lookout::tools::Defaulted(&legs.min_free_fraction), "--legs: fraction of a segment's returns in cells observed free in the last J scans (0: no test)")
      ("merge-distance", lookout::tools::Defaulted(&evidence.merge_distance_m), "merge objects whose extents are this close into one [m] (0: off)")
      ("merge-max-extent", lookout::tools::Defaulted(&evidence.merge_max_extent_m), "... when the merged object is at most this long [m]")
      ("coast-report", lookout::tools::Defaulted(&evidence.coast_report_s), "a moving track no object took is reported this long after its last measurement while returns lie on its prediction in cells seen free in the last J scans [s] (0: off)")
      ("coast-radius", lookout::tools::Defaulted(&evidence.coast_radius_m), "--coast-report: returns this close to the prediction [m]")
      ("coast-min-returns", lookout::tools::Defaulted(&evidence.coast_min_returns), "--coast-report: ... at least this many (returns) [beams]")
      ("coast-fresh-fraction", lookout::tools::Defaulted(&evidence.coast_min_fresh_fraction), "--coast-report: ... and this share of all the returns that close")
      ("coast-clear", lookout::tools::Defaulted(&evidence.coast_clear_m), "--coast-report: no reported object this close to them [m]")
      ("track-motion-displacement", lookout::tools::Defaulted(&tracker.moving_min_displacement_m), "--track-motion: a track must have moved this far from where it was born [m]")
      ("track-motion-speed", lookout::tools::Defaulted(&tracker.moving_min_speed_mps), "--track-motion: ... at this net speed at least [m/s]")
      ("track-motion-min-step", lookout::tools::Defaulted(&evidence.track_motion_min_step_m), "--track-motion: hold objects back only on scans after which the laser moved this far since the previous scan, a turn counting as its angle times 1 m [m] (0: every scan)")
      ("match-min-translation", lookout::tools::Defaulted(&matcher.min_translation_m), "scan matching: match a scan once odometry moved this far since the last matched one [m] (0 with --match-min-rotation 0: every scan, for logs without odometry)")
      ("match-min-rotation", lookout::tools::Defaulted(&matcher.min_rotation_deg), "scan matching: ... or turned this much [deg]")
      ("match-window", lookout::tools::Defaulted(&matcher.linear_window_m), "scan matching: search +- this around the prediction [m]")
      ("match-angular-window", lookout::tools::Defaulted(&matcher.angular_window_deg), "scan matching: ... and +- this [deg]")
      ("track-motion-origin", lookout::tools::Defaulted(&tracker.moving_origin_hit), "--track-motion: measure that distance from the Nth scan that saw the track (1: where it was born) [scans]");
  lookout::tools::AddSwitch(opts, "gate-needs-step", "hysteresis gate keeps only objects moving by --continue-min-step per scan", &m.gate_needs_step);
  lookout::tools::AddSwitch(opts, "gate-counts", "continuation: clusters kept by the hysteresis gate count towards --continue-max-scans", &m.gate_counts_as_continued);
  lookout::tools::AddSwitch(opts, "leg-detector-chains", "--legs: a person-like object of the detector starts a reported chain", &legs.detector_chains);
  lookout::tools::AddSwitch(opts, "legs", "with --leg-model: report leg-like segments near moving people as moving objects (the stance leg)", &legs.add_legs);
  lookout::tools::AddSwitch(opts, "scan-matching", "correct each scan's odometry pose against the map before the grid (scan matcher)", &scan_matching);
  lookout::tools::AddSwitch(opts, "estimate-self-mask", "find the boxes of the robot's body from this log (cells of the laser frame hit in most scans while the sensor moved) and print them as --self-box flags", &estimate_self_mask);
  lookout::tools::AddSwitch(opts, "match-predict-motion", "scan matching: seed each search with the last matched scans' motion that odometry did not explain (constant velocity; for logs without odometry)", &matcher.predict_unexplained_motion);
  lookout::tools::AddSwitch(opts, "track-motion", "report only objects whose track moved consistently (distance and speed since it was born)", &evidence.require_track_motion);
  lookout::tools::AddSwitch(opts, "predict", "constant-velocity prediction for the gates", &m.predict_velocity);
  // The old --mount took radians for theta; the dialect's angles are degrees.
  const std::vector<lookout::tools::DeprecatedFlag> deprecated = {
      {"mount", "mount-deg", "x,y,theta with theta in radians",
       [](const std::string& v) {
         auto x = ParseList("mount", v, 3);
         char text[96];
         std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", x[0], x[1], x[2] * 180 / std::numbers::pi);
         return std::string(text);
       }},
      {"objects", "jsonl", "per-scan objects as JSON lines", nullptr}};
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "track --log FILE [--gt FILE] [--json FILE] [--jsonl FILE] [--render DIR]",
                                        opts, vm, nullptr, deprecated))
    return 0;
  if (candidates == "hit") m.candidates = lg::CandidateCells::kHitOnly;
  else if (candidates == "all") m.candidates = lg::CandidateCells::kAllObserved;
  else throw lookout::tools::UsageError("--candidates '" + candidates + "': expected hit or all");
  if (static_rule == "persistent") m.static_rule = lg::StaticNeighbourRule::kPersistent;
  else if (static_rule == "confident") m.static_rule = lg::StaticNeighbourRule::kConfident;
  else if (static_rule == "either") m.static_rule = lg::StaticNeighbourRule::kEither;
  else throw lookout::tools::UsageError("--static-rule '" + static_rule + "': expected either, persistent or confident");
  if (m.static_rule != lg::StaticNeighbourRule::kConfident && m.static_min_occupied > g.history_scans)
    throw lookout::tools::UsageError("--static-min-occupied " + std::to_string(m.static_min_occupied) +
                                     " exceeds --history " + std::to_string(g.history_scans));
  g.collect_observed_occupied = m.candidates == lg::CandidateCells::kAllObserved;
  if (!roi_text.empty()) {
    const auto v = ParseList("roi", roi_text, 4);
    score.roi = Eigen::Vector4d(v[0], v[1], v[2], v[3]);
  }
  if (read.ros_pose != "auto" && read.ros_pose != "odom" && read.ros_pose != "tf" && read.ros_pose != "none")
    throw lookout::tools::UsageError("--pose-source '" + read.ros_pose + "': expected auto, odom, tf or none");
  if (!mount_text.empty()) {
    const auto v = ParseList("mount-deg", mount_text, 3);
    read.mount = {v[0], v[1], v[2] * std::numbers::pi / 180};
  }
  if (render_every < 1) throw lookout::tools::UsageError("--render-every must be >= 1");
  lg::SelfFilterOptions self_filter;
  try {
    for (const auto& t : self_box_texts) self_filter.boxes.push_back(lg::ParseLaserBox(t, "--self-box"));
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  lg::GridRenderOptions ro;
  ro.width_m = ro.height_m = render_size;
  ro.metres_per_pixel = render_mpp;
  try {
    m.Validate();
    legs.Validate();
    evidence.Validate();
    tracker.Validate();
    score.Validate();
    truth_speed.group_m = score.group_truths_m;
    truth_speed.Validate();
    if (!(gt_min_speed >= 0) || !std::isfinite(gt_min_speed))
      throw std::invalid_argument("--gt-min-speed " + std::to_string(gt_min_speed) + ": must be >= 0 (0: every labelled object)");
    if (gt_min_speed > 0 && gt_path.empty()) throw std::invalid_argument("--gt-min-speed needs --gt FILE (the labels to score)");
    ro.Validate();
    // In the user's unit, PoseJitterOptions's own bound.
    const double max_heading_deg = ds::PoseJitterOptions::kMaxHeadingRad * 180 / std::numbers::pi;
    if (!(heading_jitter_deg >= 0 && heading_jitter_deg <= max_heading_deg)) {
      char want[64];
      std::snprintf(want, sizeof want, ": must lie in [0, %.2f] deg", max_heading_deg);
      throw std::invalid_argument("--heading-jitter " + lookout::ShortestText(heading_jitter_deg) + want);
    }
    jitter.heading_rad = heading_jitter_deg * std::numbers::pi / 180;
    jitter.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }

  ds::LaserLog log = ds::ReadLaserLog(log_path, read);
  std::cerr << log_path << ": " << log.report.Summary() << "\n";
  for (const auto& p : log.report.problems) std::cerr << "  " << p << "\n";
  if (log.scans.empty()) throw std::runtime_error(log_path + ": no usable scans");
  ds::JitterPoses(&log.scans, jitter);
  if (!origin_text.empty()) {
    const auto v = ParseList("origin", origin_text, 2);
    g.origin_x_m = v[0];
    g.origin_y_m = v[1];
  } else {
    g.origin_x_m = log.scans[0].laser_pose.x - g.width_m / 2;
    g.origin_y_m = log.scans[0].laser_pose.y - g.height_m / 2;
  }
  try {
    g.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }

  std::optional<ds::GroundTruth> gt;
  ds::TruthSpeedReport speeds;
  if (!gt_path.empty()) {
    gt = ds::ReadGroundTruthCsv(gt_path);
    std::cerr << gt_path << ": " << gt->rows << " rows, " << gt->skipped << " skipped, "
              << gt->by_scan.size() << " scans labelled, frame "
              << (gt->frame == ds::GroundTruthFrame::kGlobal ? "odom" : "laser") << "\n";
    for (const auto& p : gt->problems) std::cerr << "  " << p << "\n";
    if (gt_min_speed > 0) {
      std::vector<double> stamps;
      std::vector<lookout::Pose2D> poses;
      for (const auto& scan : log.scans) stamps.push_back(scan.timestamp), poses.push_back(scan.laser_pose);
      try {
        speeds = ds::EstimateTruthSpeeds(&*gt, stamps, poses, truth_speed);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(gt_path + ": --gt-min-speed: " + e.what());
      }
      std::cerr << gt_path << ": speeds of " << speeds.from_column << " labels from its speed_mps column, "
                << speeds.estimated << " estimated over " << truth_speed.window_s << " s, " << speeds.unknown
                << " unknown (scored as moving); labels slower than " << gt_min_speed << " m/s are not scored\n";
    }
  }
  const ds::LaserStaticMap static_map = ds::LaserStaticMap::Build(log.scans);

  lg::LaserPipelineOptions pipeline_options;
  pipeline_options.grid = g;
  pipeline_options.objects = m;
  if (!leg_model_path.empty()) legs.model = std::make_shared<const lg::LegModel>(lg::LoadLegModel(leg_model_path));
  pipeline_options.legs = legs;
  pipeline_options.scan_matching = scan_matching;
  pipeline_options.matcher = matcher;
  pipeline_options.evidence = evidence;
  pipeline_options.tracker = tracker;
  pipeline_options.self_filter = self_filter;
  pipeline_options.track = !objects_path.empty();  // the tracks go into the JSON lines (the objects do not change)
  lg::LaserPipeline pipeline(pipeline_options);
  ds::TrackScorer scorer(score);
  lg::SelfMaskEstimator self_mask;
  lookout::LineWriter objects;
  if (!objects_path.empty()) objects = lookout::LineWriter(objects_path);
  // The report lines go to stderr when stdout carries JSON.
  std::ostream& report = lookout::IsStandardOutput(objects_path) || lookout::IsStandardOutput(json_path)
                             ? std::cerr : std::cout;
  // SIGINT / SIGTERM: stop after the scan in progress; the metrics cover the scans read.
  lookout::tools::InstallInterruptHandler();
  cv::VideoWriter video;
  if (!render_dir.empty()) std::filesystem::create_directories(render_dir);

  double busy_s = 0.0;
  int64_t total_objects = 0, static_false = 0, skipped_pose = 0, frames = 0, matched = 0, merged = 0, held_back = 0, legs_added = 0,
          self_filtered = 0, person_like = 0, coast_reported = 0;
  size_t processed = 0;
  for (size_t k = 0; k < log.scans.size() && !lookout::tools::Interrupted(); ++k, ++processed) {
    const auto& scan = log.scans[k];
    const auto t0 = std::chrono::steady_clock::now();
    const lg::MovingDetection& det = pipeline.Process(scan);
    const lg::ScanInsertStats& stats = pipeline.insert_stats();
    busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (stats.pose_outside_map) ++skipped_pose;
    matched += pipeline.match().matched;
    merged += pipeline.merged();
    held_back += pipeline.held_back();
    coast_reported += pipeline.coasted();
    total_objects += static_cast<int64_t>(det.objects.size());
    legs_added += pipeline.legs_added();
    self_filtered += pipeline.self_filtered();
    // The raw ranges (the body is what is sought) at the corrected pose: on a log without
    // odometry only the matcher tells whether the sensor moved.
    if (estimate_self_mask) self_mask.Add(scan, pipeline.laser_pose());
    // The objects are in the map frame (odometry corrected by the scan matcher); the static
    // map and a ground truth in the log's odometry frame map through the correction.
    const lookout::Pose2D correction = pipeline.correction();
    const lookout::Pose2D& laser = pipeline.laser_pose();
    std::vector<Eigen::Vector2d> centroids;
    for (const auto& o : det.objects) {
      centroids.push_back(o.centroid);
      // NaN (no segment on the object) compares false: not counted as person-like.
      if (legs.model && o.person_score >= legs.model->decision_threshold) ++person_like;
      if (static_map.NearStatic(correction.ToLocal(o.centroid), static_radius)) ++static_false;
    }
    if (objects.is_open()) {
      nlohmann::json line = {{"scan", k}, {"stamp", scan.timestamp},
                             {"laser", {laser.x, laser.y, laser.theta}},
                             {"eq3_moving", det.eq3_moving}, {"relabelled_static", det.relabelled_static},
                             {"kept_by_gate", det.kept_by_gate}, {"continued", det.continued},
                             {"rejected_grazing", det.rejected_grazing}, {"lost", det.lost}, {"unsupported", det.unsupported}, {"split", det.split}, {"grazing_cells", det.grazing_cells}, {"merged", pipeline.merged()}, {"held_back", pipeline.held_back()}, {"coast_reported", pipeline.coasted()},
                             {"legs_added", pipeline.legs_added()}, {"self_filtered", pipeline.self_filtered()}};
      if (scan_matching)
        line["match"] = {{"moved", pipeline.match().moved}, {"matched", pipeline.match().matched},
                         {"points", pipeline.match().points}, {"score", pipeline.match().score}};
      auto& arr = line["objects"] = nlohmann::json::array();
      for (const auto& o : det.objects)
        arr.push_back({{"id", o.id}, {"x", o.centroid.x()}, {"y", o.centroid.y()}, {"cells", o.cells}, {"coasted", o.coasted},
                       {"min", {o.min.x(), o.min.y()}}, {"max", {o.max.x(), o.max.y()}},
                       {"person_score", Number(o.person_score)}, {"from_legs", o.from_legs},
                       {"on_static", static_map.NearStatic(correction.ToLocal(o.centroid), static_radius)}});
      if (!pipeline.tracks().empty()) {
        auto& tr = line["tracks"] = nlohmann::json::array();
        for (const auto& t : pipeline.tracks())
          tr.push_back({{"id", t.id}, {"x", t.position.x()}, {"y", t.position.y()}, {"vx", t.velocity.x()}, {"vy", t.velocity.y()},
                        {"hits", t.hits}, {"confirmed", t.confirmed}, {"moving", t.moving}, {"object", t.measurement_index},
                        {"born", {t.born.x(), t.born.y()}}, {"born_time", t.born_time}});
      }
      if (legs.model) {
        auto& segs = line["segments"] = nlohmann::json::array();
        for (size_t i = 0; i < pipeline.segments().size(); ++i) {
          const auto& sg = pipeline.segments()[i];
          segs.push_back({{"x", sg.centroid.x()}, {"y", sg.centroid.y()}, {"points", sg.points.size()},
                          {"score", pipeline.segment_scores()[i]}});
        }
      }
      objects.Write(line.dump());
    }
    if (gt) {
      const auto it = gt->by_scan.find(static_cast<int64_t>(k));
      if (it != gt->by_scan.end()) {
        std::vector<Eigen::Vector2d> truths;
        std::vector<char> slow;
        for (const auto& p : it->second) {
          truths.push_back(gt->frame == ds::GroundTruthFrame::kLaser ? laser.ToParent(p.position)
                                                                     : correction.ToParent(p.position));
          slow.push_back(gt_min_speed > 0 && p.speed_mps < gt_min_speed);  // NaN (unknown) compares false: scored
        }
        scorer.AddScan({laser.x, laser.y}, truths, centroids, slow);
      }
    }
    if ((!render_dir.empty() || !video_path.empty()) && k % render_every == 0) {
      const lookout::Pose2D& robot = pipeline.robot_pose();
      ro.center = {robot.x, robot.y};
      ro.outlines = lg::LaserBoxOutlines(self_filter.boxes, laser);
      if (legs.model) ro.person_min_score = legs.model->decision_threshold;
      const cv::Mat img = lg::RenderGrid(pipeline.grid(), det, robot, ro);
      if (!render_dir.empty()) {
        char name[64];
        std::snprintf(name, sizeof name, "frame_%06zu.png", k);
        lookout::WriteImageAtomically(std::filesystem::path(render_dir) / name, img);
      }
      if (!video_path.empty()) {
        if (!video.isOpened() &&
            !video.open(video_path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, img.size()))
          throw std::runtime_error(video_path + ": cannot open video writer");
        video << img;
      }
      ++frames;
    }
  }
  const bool interrupted = processed < log.scans.size();
  if (interrupted) std::cerr << "interrupted after " << processed << " of " << log.scans.size() << " scans\n";
  const double n = static_cast<double>(std::max<size_t>(processed, 1));
  const double rate = busy_s > 0 ? processed / busy_s : 0.0;
  report << processed << " scans, " << rate << " scans/s (grid + moving objects, one thread), "
            << total_objects / n << " objects/scan, " << static_false / n
            << " objects/scan on static structure";
  if (legs.model)
    report << ", " << legs_added / n << " leg objects/scan added, " << person_like / n
           << " person-like objects/scan (leg model)";
  if (skipped_pose) report << ", " << skipped_pose << " scans skipped (laser outside the grid)";
  if (scan_matching) report << ", " << matched << " scans matched";
  if (evidence.require_track_motion) report << ", " << held_back / n << " objects/scan held back (track not moving)";
  if (merged) report << ", " << merged / n << " merged/scan";
  if (frames) report << ", " << frames << " frames rendered";
  if (!self_filter.boxes.empty()) report << ", " << self_filtered / n << " returns/scan on the robot's body (--self-box)";
  report << "\n";
  nlohmann::json j;
  if (estimate_self_mask) {
    const auto boxes = self_mask.Boxes();
    auto& jb = j["self_mask"] = {{"moving_scans", self_mask.moving_scans()}, {"boxes", nlohmann::json::array()}};
    report << "self mask from " << self_mask.moving_scans() << " scans taken while the sensor moved: ";
    if (self_mask.moving_scans() == 0) report << "none (the sensor never moved: the body cannot be told from the world)";
    else if (boxes.empty()) report << "no body cells found";
    for (const auto& b : boxes) {
      report << "--self-box " << lg::LaserBoxText(b) << " ";
      jb["boxes"].push_back({b.x_min, b.y_min, b.x_max, b.y_max});
    }
    report << "\n";
    if (!boxes.empty()) report << "  (lookout run / the ROS node: laser.self_boxes: " << lg::LaserBoxesFlow(boxes) << ")\n";
  }
  if (gt) {
    const auto s = scorer.Result();
    report << "precision " << s.precision << " recall " << s.recall << " f1 " << s.f1
              << " median error " << s.median_position_error_m << " m over " << s.scored_scans
              << " scored scans (match radius " << score.match_radius_m << " m)\n";
    j["precision"] = Number(s.precision);
    j["recall"] = Number(s.recall);
    j["f1"] = Number(s.f1);
    j["median_position_error_m"] = Number(s.median_position_error_m);
    j["mean_position_error_m"] = Number(s.mean_position_error_m);
    j["true_positives"] = s.true_positives;
    j["false_positives"] = s.false_positives;
    j["false_negatives"] = s.false_negatives;
    j["scored_scans"] = s.scored_scans;
    if (gt_min_speed > 0) {
      report << "  labelled objects slower than " << gt_min_speed << " m/s not scored: " << s.ignored_truths
             << ", objects on them " << s.ignored_detections << "\n";
      j["gt_min_speed_mps"] = gt_min_speed;
      j["gt_speed_window_s"] = truth_speed.window_s;
      if (truth_speed.link_m > 0) j["gt_speed_link_m"] = truth_speed.link_m;
      j["ignored_truths"] = s.ignored_truths;
      j["ignored_detections"] = s.ignored_detections;
      j["truth_speeds"] = {{"from_column", speeds.from_column}, {"estimated", speeds.estimated}, {"unknown", speeds.unknown}};
    }
  } else {
    j["scored_scans"] = 0;
  }
  j["match_radius_m"] = score.match_radius_m;
  j["scans"] = processed;
  j["interrupted"] = interrupted;
  j["scans_per_second"] = rate;
  j["objects_per_scan"] = total_objects / n;
  j["matched_scans"] = matched;
  j["held_back_objects_per_scan"] = held_back / n;
  j["merged_objects_per_scan"] = merged / n;
  j["static_false_objects_per_scan"] = static_false / n;
  j["legs_added_per_scan"] = legs_added / n;
  j["coast_reported_objects_per_scan"] = coast_reported / n;
  // With --leg-model: the objects whose person_score reaches the model's decision threshold.
  // On an unlabelled log this tells a person walking among the objects from ghosts on walls.
  if (legs.model) j["person_like_objects_per_scan"] = person_like / n;
  j["self_filtered_returns_per_scan"] = self_filtered / n;
  j["skipped_lines"] = log.report.skipped;
  j["options"] = {{"resolution_m", g.resolution_m}, {"history_scans", g.history_scans}, {"ratio_n", m.ratio_n},
                  {"candidates", candidates}, {"neighbour_radius", m.static_neighbour_radius}, {"static_min_probability", m.static_min_probability}, {"static_max_free", m.static_max_free},
                  {"static_rule", static_rule}, {"static_min_occupied", m.static_min_occupied},
                  {"cluster_distance_m", m.cluster_distance_m}, {"min_cells", m.min_cells},
                  {"track_gate_m", m.track_gate_m}, {"track_min_cells", m.track_min_cells},
                  {"continue_gate_m", m.continue_gate_m}, {"continue_max_scans", m.continue_max_scans},
                  {"continue_min_free", m.continue_min_free}, {"gate_counts_as_continued", m.gate_counts_as_continued}, {"continue_min_step_m", m.continue_min_step_m}, {"gate_needs_step", m.gate_needs_step}, {"still_min_age", m.still_min_age}, {"predict_velocity", m.predict_velocity}, {"max_step_m", m.max_step_m},
                  {"max_depth_m", m.max_depth_m}, {"depth_ratio", m.depth_ratio}, {"lost_max_scans", m.lost_max_scans}, {"min_support_cells", m.min_support_cells}, {"lost_gate_growth_m", m.lost_gate_growth_m}, {"split_min_separation_m", m.split_min_separation_m}, {"max_incidence_deg", m.max_incidence_deg}, {"incidence_window", m.incidence_window}, {"incidence_link", m.incidence_link}, {"blob_min_cells", m.blob_min_cells}, {"blob_confirm_scans", m.blob_confirm_scans}, {"blob_link_m", m.blob_link_m}, {"blob_max_width_m", m.blob_max_width_m}, {"blob_min_jump_m", m.blob_min_jump_m}, {"blob_min_range_m", m.blob_min_range_m}, {"blob_static_radius_m", m.blob_static_radius_m}, {"recede_max_m", m.recede_max_m}, {"recede_min_m", m.recede_min_m}, {"recede_min_range_m", m.recede_min_range_m}, {"recede_max_step_m", m.recede_max_step_m}, {"recede_max_turn_rad", m.recede_max_turn_rad},
                  {"scan_matching", scan_matching}, {"match_min_translation_m", matcher.min_translation_m}, {"match_min_rotation_deg", matcher.min_rotation_deg}, {"match_window_m", matcher.linear_window_m}, {"match_angular_window_deg", matcher.angular_window_deg}, {"match_predict_motion", matcher.predict_unexplained_motion}, {"track_motion", evidence.require_track_motion},
                  {"track_motion_displacement_m", tracker.moving_min_displacement_m}, {"track_motion_speed_mps", tracker.moving_min_speed_mps}, {"track_motion_origin", tracker.moving_origin_hit}, {"track_motion_min_step_m", evidence.track_motion_min_step_m},
                  {"merge_distance_m", evidence.merge_distance_m}, {"merge_max_extent_m", evidence.merge_max_extent_m}, {"coast_report_s", evidence.coast_report_s}, {"p_occ", g.p_occ}, {"p_free", g.p_free}, {"p_min", g.p_min}, {"p_max", g.p_max},
                  {"leg_model", leg_model_path}, {"legs", legs.add_legs}, {"leg_reach_m", legs.reach_m}, {"leg_memory_s", legs.memory_s},
                  {"leg_same_object_m", legs.same_object_m}, {"leg_min_free_fraction", legs.min_free_fraction},
                  {"leg_track_gate_m", legs.track_gate_m}, {"leg_track_max_s", legs.track_max_s},
                  {"leg_chain_score_offset", legs.chain_score_offset}, {"leg_structure_min_fraction", legs.structure_min_fraction}, {"leg_structure_memory_s", legs.structure_memory_s}, {"leg_min_travel_m", legs.min_travel_m}};
  j["options"]["self_boxes"] = nlohmann::json::array();
  for (const auto& b : self_filter.boxes) j["options"]["self_boxes"].push_back({b.x_min, b.y_min, b.x_max, b.y_max});
  if (score.roi) j["roi"] = {(*score.roi)[0], (*score.roi)[1], (*score.roi)[2], (*score.roi)[3]};
  if (score.max_range_m > 0) j["max_range_m"] = score.max_range_m;
  if (jitter.xy_m > 0 || jitter.heading_rad > 0) {
    j["pose_jitter_m"] = jitter.xy_m;
    j["heading_jitter_deg"] = heading_jitter_deg;
    j["jitter_seed"] = jitter.seed;
  }
  if (score.group_truths_m > 0) j["gt_group_m"] = score.group_truths_m;
  if (!json_path.empty()) lookout::WriteOutput(json_path, j.dump(2) + "\n");
  return 0;
}
