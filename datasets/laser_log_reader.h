// Readers for 2D laser logs: CARMEN FLASER, CARMEN ROBOTLASER1 (with ODOM records),
// the CMU 16-831 format (L/O records, centimetres), BreezySLAM .dat, and ROS1 bags (sensor_msgs/LaserScan,
// datasets/ros_bag_reader.h). The format is detected from the content and gzip files
// (magic 1f 8b) are decompressed on the fly (Boost.Iostreams).
//
// Output: LaserScan values (common/laser_scan.h) with no-return readings as
// +inf and invalid readings as NaN, so downstream code need not know the log's
// conventions. Per format:
//   FLASER n r1..rn x y theta odom_x odom_y odom_theta ...: 180 deg from -90 deg; n =
//     180/360 means 1/0.5 deg steps, otherwise 180/(n-1); readings >= 80 m or at a known
//     sensor maximum (50.0, 32.767/32.768) are no return. (x, y, theta) is taken as the
//     robot pose; the laser pose is it composed with options.mount.
//   ROBOTLASER1 ... n r1..rn n_rem rem... laser_x laser_y laser_theta robot_x robot_y
//     robot_theta ...: angles and max range from the record; a reading >= max_range is no
//     return and 0.0 invalid; the laser pose is the logged one (it includes the mount)
//     unless options.apply_mount_to_robotlaser, then robot pose composed with mount.
//   CMU "L x y theta xl yl thetal r1..r180 ts" (cm, 180 beams at 1 deg from -90 deg):
//     (xl, yl, thetal) is the laser pose; readings >= 8000 cm are no return.
//   BreezySLAM / CoreSLAM ".dat" (a line per scan, every token a number: time in
//     microseconds, an unused field, the left and right wheel odometers in ticks, 20 unused
//     fields, n ranges in mm, one trailing field): a Hokuyo URG-04LX, the beams
//     360/1024 deg apart centred on the heading (682 of them: 240 deg), counter-clockwise;
//     readings under 20 mm are its error codes (invalid) and readings at or beyond
//     breezyslam_max_range_m are no return. The robot pose is integrated from the
//     odometers (a differential drive: options.breezyslam_*), starting at the origin;
//     the laser pose is it composed with options.mount.
// Bad input never throws past the file's opening: malformed lines, bad numbers,
// beam-count mismatches and a truncated (gzip) file are counted in the report (with the
// first problems as "file:line: reason") and the rest of the file is read. Throws
// std::runtime_error naming the file when it cannot be opened or holds no known record.
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "common/laser_scan.h"

namespace lookout::datasets {

enum class LaserLogFormat { kUnknown, kCarmen, kCmu, kRosBag, kBreezySlam };

struct LaserLogReadOptions {
  Pose2D mount;                      // laser pose in the robot frame
  bool apply_mount_to_robotlaser = false;  // see the header comment
  std::string ros_topic;                   // ROS bags: the LaserScan topic (empty: the only one)
  // ROS bags, the robot poses (datasets/ros_bag_reader.h): auto (nav_msgs/Odometry, else
  // /tf ros_odom_frame -> ros_base_frame, else none), odom, tf or none (the origin).
  std::string ros_pose = "auto";
  std::string ros_odom_topic;              // empty: the bag's only nav_msgs/Odometry topic
  std::string ros_odom_frame = "odom";
  std::string ros_base_frame = "base_link";  // with odometry: its child_frame_id instead
  int max_problems_kept = 20;
  // BreezySLAM logs: the wheels' geometry (shared/datasets/README.md: 2000 ticks a turn,
  // wheel radius 77 mm, half axle 165 mm) and the URG-04LX's range.
  double breezyslam_ticks_per_turn = 2000;
  double breezyslam_wheel_radius_m = 0.077;
  double breezyslam_half_axle_m = 0.165;
  double breezyslam_max_range_m = 5.6;
};

struct LaserLogReport {
  LaserLogFormat format = LaserLogFormat::kUnknown;
  int64_t lines = 0;
  int64_t scans = 0;
  int64_t odometry = 0;       // ODOM / O records
  int64_t ignored = 0;        // comments, blank lines, other known record types
  int64_t skipped = 0;        // malformed lines (each also counted below)
  int64_t bad_number = 0;
  int64_t beam_count_mismatch = 0;
  int64_t bad_pose = 0;       // non-finite pose values
  int64_t invalid_ranges = 0; // NaN, inf, negative or zero readings kept as invalid/no return
  bool truncated = false;     // the file ended inside a record or a gzip stream broke
  std::string poses;          // ROS bags: where the robot poses came from (empty: none, the origin)
  std::string mount_from;     // ROS bags: "tf base -> laser" when the mount is the bag's
  int64_t outside_poses = 0;  // ROS bags: scans dropped, outside the time span of the poses
  std::vector<std::string> problems;  // the first max_problems_kept, "file:line: reason"

  std::string Summary() const;  // one line: counts of what was read and skipped
};

struct LaserLog {
  std::vector<LaserScan> scans;  // in file order; scan_index = position here
  LaserLogReport report;
};

LaserLog ReadLaserLog(const std::filesystem::path& path, const LaserLogReadOptions& options = {});
// Same, from a stream of (already decompressed) text; `name` is used in problem lines.
LaserLog ParseLaserLog(std::istream& in, const std::string& name,
                       const LaserLogReadOptions& options = {});

}  // namespace lookout::datasets
