// Reads sensor_msgs/LaserScan messages from a ROS1 bag (format 2.0) without ROS, with the
// robot's poses from nav_msgs/Odometry or /tf and the laser's mount from /tf_static or
// /tf: the recordings robots running ROS make (the paper's system is ROS based), read
// directly instead of through a CARMEN export. Hand-written rather than rosbag_storage:
// it needs no ROS install (the program and its tests build everywhere), steps over
// damaged stretches and cut-off files, and is tested against bags Debian's rosbag writes
// (tests/datasets/ros_bag_reader_test.cc, tests/tools/track_command_test.cc).
//
// Format (wiki.ros.org/Bags/Format/2.0): "#ROSBAG V2.0\n", then records, each
// <int32 header_len><header: <int32 len>name=value ...><int32 data_len><data>. Read here:
// the bag header (op 0x03: index_pos), chunks (op 0x05; compression none, bz2 through
// Boost.Iostreams, lz4 frames through liblz4) and, inside them, connections (op 0x07: topic
// and type) and messages (op 0x02: conn, time). Index records (0x04, 0x06) are skipped:
// the chunks hold everything, in recording order. Reading stops at index_pos, or at the
// end of the file for a bag that was never indexed (a recording that was cut off).
//
// LaserScan -> LaserScan: start_angle = angle_min, angle_increment, min/max_range
// = range_min/range_max, ranges as recorded (REP 117: +inf no return, -inf and NaN
// invalid; LaserScan::Kind applies the same rules and treats readings >= range_max
// as no return), timestamp = header.stamp (the record's time when the stamp is 0).
//
// Poses (options.ros_pose; the yaw of each quaternion, the planar part of each pose):
//  - auto: the nav_msgs/Odometry topic (options.ros_odom_topic, or the bag's only one;
//    several and none chosen is an error that lists them), whose child_frame_id is the
//    robot's base frame; else the /tf transforms ros_odom_frame -> ros_base_frame
//    ("odom" -> "base_link"); else none;
//  - odom, tf: only that one (an error when the bag has none); none: the origin.
//  The robot pose of a scan is the poses' linear interpolation at its timestamp (theta the
//  shorter way round), the nearest end's within 0.1 s of either end; scans outside are
//  dropped (report.outside_poses). Without poses the robot is at the origin.
// Mount: options.mount unless it is the identity; then, when the bag has it, the chain of
// transforms from the base frame to the scans' header.frame_id (tf2_msgs/TFMessage on
// /tf_static, else the latest on /tf), composed in the plane; else the identity. The
// laser pose of a scan is robot pose ∘ mount. report.poses / mount_from say which.
//
// Topic: options.topic, or the bag's only LaserScan topic; several and none chosen is an
// error that lists them. Bad input never throws past the opening: a message that does not
// parse as a LaserScan, an unknown compression, or a chunk that does not decompress is
// skipped, counted and described ("file: byte N: reason"), and a file that ends inside a
// record sets `truncated`. Throws std::runtime_error naming the file when it cannot be
// opened, is not a version 2.0 bag, or has no LaserScan messages on the chosen topic.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "datasets/laser_log_reader.h"

namespace lookout::datasets {

// True when `head` (a file's first bytes) starts with a ROS bag's "#ROSBAG V" line (any
// version); IsRosBag reads them from the file.
bool StartsLikeRosBag(std::string_view head);
bool IsRosBag(const std::filesystem::path& path);

struct RosBagTopic {
  std::string name;
  std::string type;       // e.g. "sensor_msgs/LaserScan"
  int64_t messages = 0;
};

struct RosBagLaserLog {
  LaserLog log;                     // report.format = kRosBag; report.lines counts records
  std::string topic;                // the topic read
  std::vector<RosBagTopic> topics;  // every topic of the bag, in order of first connection
};

// options.ros_topic chooses the topic and options.mount places the laser on the robot.
RosBagLaserLog ReadRosBagLaserScans(const std::filesystem::path& path, const LaserLogReadOptions& options = {});

}  // namespace lookout::datasets
