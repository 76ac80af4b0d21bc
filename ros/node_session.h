// The boundary between lookout_node's ROS side (lookout_node.cc, compiled as C++17: the
// ROS 1 message headers use std::allocator<void>::rebind, which C++20 removed) and the
// runtime (node_session.cc, C++20 like the rest of the project). Plain values only: no
// ROS type and no project type crosses it.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lookout::ros_node {

struct NodeScan {
  double t = 0;  // header.stamp [s]
  float angle_min = 0, angle_increment = 0, range_min = 0, range_max = 0;
  std::vector<float> ranges;
  std::array<double, 3> robot{0, 0, 0};  // x, y, theta in the odom frame
  std::array<double, 3> mount{0, 0, 0};  // the laser on the robot
};

struct NodeTrack {
  int id = 0;
  double x = 0, y = 0, vx = 0, vy = 0;
  bool measured = false;
};

struct NodeCycle {
  double t = 0;
  std::array<double, 3> robot{0, 0, 0};
  double pan = 0;                  // reported by the unit [rad]
  bool has_pan_command = false;
  double pan_command = 0;          // [rad]
  std::vector<NodeTrack> tracks;
  int target_id = -1;
  double target_x = 0, target_y = 0;
  bool camera_frame = false, is_pedestrian = false, target_in_view = false;
  double predicted_column = 0;
  std::vector<cv::Rect> boxes;
  cv::Rect roi;
  const cv::Mat* image = nullptr;  // the frame (valid during the callback), or null
};

struct NodeGrid {
  int width = 0, height = 0;
  double resolution = 0, origin_x = 0, origin_y = 0;
  std::vector<int8_t> data;  // row-major from (origin_x, origin_y): 100 occupied, 0 free, -1 unknown
};

struct NodeHooks {
  std::function<bool(NodeScan*)> next_scan;      // false: the run ends
  std::function<bool(cv::Mat*)> frame;           // the camera (BGR), or empty: none
  std::function<void(const NodeCycle&)> on_cycle;
  std::function<bool()> stop;
  double grid_every_s = 1, grid_size_m = 20, grid_resolution_m = 0.1;
  std::function<void(const NodeGrid&)> on_grid;  // every grid_every_s of laser time
};

// The robot configuration of `yaml` (the YAML of configs/robot.example.yml; throws
// std::runtime_error or std::invalid_argument naming the key): its laser.mount.
std::array<double, 3> ConfigMount(const std::string& yaml);

// Runs `lookout run`'s session (tools/run/robot_session.h) on the hooks' scans and camera.
// Returns the summary JSON; notes get the session's notes.
std::string RunNodeSession(const std::string& yaml, const NodeHooks& hooks, std::vector<std::string>* notes);

}  // namespace lookout::ros_node
