#include "ros/node_session.h"

#include <algorithm>
#include <cmath>

#include "detect/grid/occupancy_grid.h"
#include "tools/run/robot_config.h"
#include "tools/run/robot_session.h"

namespace lookout::ros_node {
namespace {

class HookCamera : public pointing::CameraSource {
 public:
  explicit HookCamera(std::function<bool(cv::Mat*)> frame) : frame_(std::move(frame)) {}
  bool Grab(double, const Pose2D&, double, pointing::CameraFrame* frame) override {
    if (!frame_(&frame->image)) return false;
    frame->has_people_truth = false;
    frame->people.clear();
    return true;
  }

 private:
  std::function<bool(cv::Mat*)> frame_;
};

// size_m around the robot at resolution_m: 100 where any grid cell below is occupied, 0
// where the observed ones are free, -1 where none was observed.
NodeGrid Downsample(const grid::OccupancyGrid& g, const Pose2D& robot, double size_m, double resolution_m) {
  NodeGrid out;
  const int n = std::max(1, int(std::lround(size_m / resolution_m)));
  out.width = out.height = n;
  out.resolution = resolution_m;
  out.origin_x = std::floor((robot.x - size_m / 2) / resolution_m) * resolution_m;
  out.origin_y = std::floor((robot.y - size_m / 2) / resolution_m) * resolution_m;
  out.data.assign(size_t(n) * n, -1);
  const int k = std::max(1, int(std::lround(resolution_m / g.options().resolution_m)));
  const double cell = resolution_m / k;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const grid::CellIndex c0 = g.WorldToCell({out.origin_x + i * resolution_m + cell / 2,
                                                out.origin_y + j * resolution_m + cell / 2});
      int8_t v = -1;
      for (int b = 0; b < k && v != 100; ++b)
        for (int a = 0; a < k; ++a) {
          const grid::CellIndex c{c0.x + a, c0.y + b};
          if (!g.Contains(c)) continue;
          const int q = g.QuantizedLogOdds(c);
          if (q > 0) {
            v = 100;
            break;
          }
          if (q < 0) v = 0;
        }
      out.data[size_t(j) * n + i] = v;
    }
  return out;
}

}  // namespace

std::array<double, 3> ConfigMount(const std::string& yaml) {
  const run::RobotConfig c = run::ParseRobotConfig(yaml, "lookout_node parameters");
  return {c.log_read.mount.x, c.log_read.mount.y, c.log_read.mount.theta};
}

std::string RunNodeSession(const std::string& yaml, const NodeHooks& hooks, std::vector<std::string>* notes) {
  const run::RobotConfig config = run::ParseRobotConfig(yaml, "lookout_node parameters");
  run::SessionHooks session;
  session.laser = [&hooks](LaserScan* scan, std::vector<pointing::TruthPerson>* truth, bool* has_truth) {
    truth->clear();
    *has_truth = false;
    NodeScan s;
    if (!hooks.next_scan(&s)) return false;
    scan->timestamp = s.t;
    scan->start_angle = s.angle_min;
    scan->angle_increment = s.angle_increment;
    scan->min_range = std::isfinite(s.range_min) && s.range_min > 0 ? s.range_min : 0.0f;
    scan->max_range = std::isfinite(s.range_max) && s.range_max > 0 ? s.range_max : 0.0f;
    scan->ranges = std::move(s.ranges);
    scan->robot_pose = {s.robot[0], s.robot[1], s.robot[2]};
    scan->laser_pose = scan->robot_pose.Compose({s.mount[0], s.mount[1], s.mount[2]});
    return true;
  };
  if (hooks.frame) session.camera = std::make_unique<HookCamera>(hooks.frame);
  double last_grid_t = -1e300;
  session.on_cycle = [&](const pointing::CycleRecord& r, const run::GridLaserSource& laser) {
    NodeCycle c;
    c.t = r.t;
    c.robot = {r.robot.x, r.robot.y, r.robot.theta};
    c.pan = r.pan;
    c.has_pan_command = r.pan_command.has_value();
    c.pan_command = r.pan_command.value_or(0.0);
    for (const auto& tr : r.tracks)
      c.tracks.push_back({tr.id, tr.position.x(), tr.position.y(), tr.velocity.x(), tr.velocity.y(), tr.measured});
    c.target_id = r.target_id;
    c.target_x = r.target_position.x();
    c.target_y = r.target_position.y();
    c.camera_frame = r.camera_frame;
    c.is_pedestrian = r.is_pedestrian;
    c.target_in_view = r.target_in_view;
    c.predicted_column = r.predicted_column;
    c.boxes = r.boxes;
    c.roi = r.roi;
    c.image = r.frame && !r.frame->image.empty() ? &r.frame->image : nullptr;
    if (hooks.on_cycle) hooks.on_cycle(c);
    if (hooks.on_grid && r.t - last_grid_t >= hooks.grid_every_s) {
      last_grid_t = r.t;
      hooks.on_grid(Downsample(laser.grid(), r.robot, hooks.grid_size_m, hooks.grid_resolution_m));
    }
  };
  const run::SessionResult result = run::RunRobotSession(config, {}, hooks.stop, &session);
  if (notes) *notes = result.notes;
  return result.summary_json.dump();
}

}  // namespace lookout::ros_node
