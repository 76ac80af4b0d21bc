// lookout_node: the runtime of `lookout run` on a ROS 1 robot.
//
// Inputs: `scan` (sensor_msgs/LaserScan), the robot pose from `odom` (nav_msgs/Odometry)
// or, when no odometry comes, tf odom_frame -> base_frame; the laser mount from tf
// base_frame -> the scan's frame (else laser.mount); `image` (sensor_msgs/Image through
// image_transport) as the camera when camera.source is `ros` (the default here).
// The same session as `lookout run` (through ros/node_session.h, since this file is
// C++17 for the ROS headers; tools/run/robot_session.h, SessionHooks: the scans
// and the camera come from the topics; the PTU is ptu.device: the emulator or a serial
// FLIR PTU through the project's driver). Outputs, each cycle, in odom_frame:
//   ~objects (visualization_msgs/MarkerArray), ~tracks (geometry_msgs/PoseArray),
//   ~target (geometry_msgs/PointStamped), ~target_is_person (std_msgs/Bool, on camera
//   frames), ~pan_command (sensor_msgs/JointState, joint "ptu_pan" [rad], the FLIR PTU
//   driver's convention), ~pan (sensor_msgs/JointState, the unit's reported pan),
//   ~image_boxes (sensor_msgs/Image: the frame with the detector's boxes and Tu), and
//   every grid_every_s ~grid (nav_msgs/OccupancyGrid, grid_size_m around the robot at
//   grid_resolution_m).
// Parameters: ~config (a robot YAML file, lookout run --print-config), then the private
// parameters laser/..., camera/..., detector/..., ptu/..., pointing/..., output/... with
// the keys of configs/robot.example.yml (the same key table: tools/run/robot_config.h);
// the node's own: odom_frame, base_frame, grid_every_s, grid_size_m, grid_resolution_m.
#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseArray.h>
#include <image_transport/image_transport.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>
#include <yaml-cpp/yaml.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>

#include "ros/node_session.h"

namespace lookout::ros_node {
namespace {

struct Pose2D {
  double x = 0, y = 0, theta = 0;
};

double NormalizeAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

double Yaw(double qx, double qy, double qz, double qw) {
  return std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
}

// A private parameter tree (XmlRpc) as YAML.
YAML::Node ToYaml(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt: return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return YAML::Node(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString: return YAML::Node(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node n(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) n.push_back(ToYaml(v[i]));
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node n(YAML::NodeType::Map);
      for (auto& kv : v) n[kv.first] = ToYaml(kv.second);
      return n;
    }
    default: return YAML::Node();
  }
}

void Merge(YAML::Node base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string k = kv.first.as<std::string>();
    if (kv.second.IsMap() && base[k] && base[k].IsMap()) Merge(base[k], kv.second);
    else base[k] = kv.second;
  }
}

// ~config, then the private parameters of the configuration's sections.
// ~config, then the private parameters of the configuration's sections, as the YAML of
// configs/robot.example.yml. camera.source `ros` (the node's default) is the image topic:
// *ros_camera is set and the session's own camera is none.
std::string ReadConfig(const ros::NodeHandle& pnh, bool* ros_camera) {
  YAML::Node yaml(YAML::NodeType::Map);
  std::string file;
  if (pnh.getParam("config", file) && !file.empty()) yaml = YAML::LoadFile(file);
  if (!yaml.IsMap()) yaml = YAML::Node(YAML::NodeType::Map);
  YAML::Node defaults(YAML::NodeType::Map);
  defaults["camera"]["source"] = "ros";
  Merge(defaults, yaml);
  yaml = defaults;
  for (const char* section : {"laser", "camera", "detector", "ptu", "pointing", "output"}) {
    XmlRpc::XmlRpcValue v;
    if (pnh.getParam(section, v) && v.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
      YAML::Node over(YAML::NodeType::Map);
      over[section] = ToYaml(v);
      Merge(yaml, over);
    }
  }
  *ros_camera = yaml["camera"]["source"].as<std::string>() == "ros";
  if (*ros_camera) yaml["camera"]["source"] = "none";
  // laser.source names the session's own sources; here the scan topic replaces it.
  yaml["laser"]["source"] = "simulator";
  std::stringstream text;
  text << yaml;
  return text.str();
}

struct StampedPose {
  double t;
  Pose2D pose;
};

// The scans, odometry and images the callbacks receive, handed to the session's thread.
class Inputs {
 public:
  Inputs(ros::NodeHandle& nh, const std::string& odom_frame, const std::string& base_frame, const Pose2D& mount,
         bool camera)
      : odom_frame_(odom_frame), base_frame_(base_frame), config_mount_(mount), listener_(tf_) {
    scan_sub_ = nh.subscribe("scan", 50, &Inputs::OnScan, this);
    odom_sub_ = nh.subscribe("odom", 200, &Inputs::OnOdom, this);
    if (camera) {
      it_.emplace(nh);
      image_sub_ = it_->subscribe("image", 2, &Inputs::OnImage, this);
    }
  }

  // The next scan with the robot's pose, waiting for it while the node runs.
  bool NextScan(NodeScan* out, const std::function<bool()>& stop) {
    std::unique_lock lock(mu_);
    for (;;) {
      if (stop()) return false;
      if (!scans_.empty()) break;
      cv_.wait_for(lock, std::chrono::milliseconds(50));
    }
    sensor_msgs::LaserScan::ConstPtr m = scans_.front();
    scans_.pop_front();
    const double t = m->header.stamp.toSec();
    // Odometry newer than the scan, or give up waiting after 0.2 s and use the latest.
    const auto wait_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (!stop() && (odom_.empty() || odom_.back().t < t) && got_odom_ &&
           std::chrono::steady_clock::now() < wait_until)
      cv_.wait_for(lock, std::chrono::milliseconds(10));
    Pose2D robot;
    if (!odom_.empty()) {
      robot = PoseAt(t);
    } else {
      lock.unlock();
      robot = TfPose(odom_frame_, base_frame_, m->header.stamp).value_or(Pose2D{});
      lock.lock();
    }
    if (!mount_) {
      lock.unlock();
      std::string frame = m->header.frame_id;
      if (!frame.empty() && frame.front() == '/') frame.erase(0, 1);
      const auto tf_mount = frame.empty() || frame == base_frame_ ? std::optional<Pose2D>(Pose2D{})
                                                                  : TfPose(base_frame_, frame, ros::Time(0));
      lock.lock();
      if (tf_mount) mount_ = *tf_mount;
      else if (++mount_misses_ > 20) mount_ = config_mount_;  // no tf for it: laser.mount
    }
    const Pose2D mount = mount_.value_or(config_mount_);
    out->t = t;
    out->angle_min = m->angle_min;
    out->angle_increment = m->angle_increment;
    out->range_min = m->range_min;
    out->range_max = m->range_max;
    out->ranges = m->ranges;
    out->robot = {robot.x, robot.y, robot.theta};
    out->mount = {mount.x, mount.y, mount.theta};
    return true;
  }

  // The latest image newer than the last one taken (BGR).
  bool Frame(cv::Mat* image) {
    std::lock_guard lock(mu_);
    if (image_.empty() || image_seq_ == taken_seq_) return false;
    *image = image_;
    taken_seq_ = image_seq_;
    return true;
  }

 private:
  void OnScan(const sensor_msgs::LaserScan::ConstPtr& m) {
    std::lock_guard lock(mu_);
    scans_.push_back(m);
    if (scans_.size() > 40) scans_.pop_front();  // behind: the newest scans count
    cv_.notify_all();
  }
  void OnOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard lock(mu_);
    const auto& p = m->pose.pose;
    odom_.push_back({m->header.stamp.toSec(), {p.position.x, p.position.y,
                                               Yaw(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w)}});
    while (odom_.size() > 2 && odom_.back().t - odom_.front().t > 10) odom_.pop_front();
    got_odom_ = true;
    cv_.notify_all();
  }
  void OnImage(const sensor_msgs::ImageConstPtr& m) {
    try {
      cv::Mat img = cv_bridge::toCvCopy(m, "bgr8")->image;
      std::lock_guard lock(mu_);
      image_ = img;
      ++image_seq_;
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(5, "image: %s", e.what());
    }
  }
  // Linear between the two odometry poses around t; the nearest end outside them.
  Pose2D PoseAt(double t) const {
    auto it = std::lower_bound(odom_.begin(), odom_.end(), t, [](const StampedPose& p, double v) { return p.t < v; });
    if (it == odom_.end()) return odom_.back().pose;
    if (it == odom_.begin() || it->t == t) return it->pose;
    const StampedPose& a = *(it - 1);
    const StampedPose& b = *it;
    const double f = (t - a.t) / (b.t - a.t);
    return {a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
            NormalizeAngle(a.pose.theta + f * NormalizeAngle(b.pose.theta - a.pose.theta))};
  }
  std::optional<Pose2D> TfPose(const std::string& parent, const std::string& child, const ros::Time& t) {
    try {
      const auto tr = tf_.lookupTransform(parent, child, t, ros::Duration(0.05));
      const auto& q = tr.transform.rotation;
      return Pose2D{tr.transform.translation.x, tr.transform.translation.y, Yaw(q.x, q.y, q.z, q.w)};
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }

  std::string odom_frame_, base_frame_;
  Pose2D config_mount_;
  std::optional<Pose2D> mount_;
  int mount_misses_ = 0;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::optional<image_transport::ImageTransport> it_;
  ros::Subscriber scan_sub_, odom_sub_;
  image_transport::Subscriber image_sub_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<sensor_msgs::LaserScan::ConstPtr> scans_;
  std::deque<StampedPose> odom_;
  bool got_odom_ = false;
  cv::Mat image_;
  long image_seq_ = 0, taken_seq_ = 0;
};

class Outputs {
 public:
  Outputs(ros::NodeHandle& pnh, std::string frame) : frame_(std::move(frame)), it_(pnh) {
    markers_ = pnh.advertise<visualization_msgs::MarkerArray>("objects", 5);
    tracks_ = pnh.advertise<geometry_msgs::PoseArray>("tracks", 5);
    target_ = pnh.advertise<geometry_msgs::PointStamped>("target", 5);
    person_ = pnh.advertise<std_msgs::Bool>("target_is_person", 5);
    pan_command_ = pnh.advertise<sensor_msgs::JointState>("pan_command", 5);
    pan_ = pnh.advertise<sensor_msgs::JointState>("pan", 5);
    grid_ = pnh.advertise<nav_msgs::OccupancyGrid>("grid", 1, /*latch=*/true);
    image_ = it_.advertise("image_boxes", 1);
  }

  void Publish(const NodeCycle& r) {
    ros::Time stamp;
    stamp.fromSec(r.t);
    std_msgs::Header h;
    h.stamp = stamp;
    h.frame_id = frame_;
    visualization_msgs::MarkerArray ma;
    visualization_msgs::Marker clear;
    clear.header = h;
    clear.action = visualization_msgs::Marker::DELETEALL;
    ma.markers.push_back(clear);
    geometry_msgs::PoseArray pa;
    pa.header = h;
    for (const auto& tr : r.tracks) {
      visualization_msgs::Marker m;
      m.header = h;
      m.ns = "tracks";
      m.id = tr.id;
      m.type = visualization_msgs::Marker::CYLINDER;
      m.pose.position.x = tr.x;
      m.pose.position.y = tr.y;
      m.pose.position.z = 0.9;
      m.pose.orientation.w = 1;
      m.scale.x = m.scale.y = 0.4;
      m.scale.z = 1.8;
      const bool target = tr.id == r.target_id;
      m.color.r = target ? 1.0f : 0.2f;
      m.color.g = target ? 0.2f : 0.6f;
      m.color.b = target ? 0.2f : 1.0f;
      m.color.a = tr.measured ? 0.9f : 0.4f;
      m.lifetime = ros::Duration(0.5);
      ma.markers.push_back(m);
      visualization_msgs::Marker text = m;
      text.ns = "ids";
      text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      text.text = std::to_string(tr.id) + (target ? (r.camera_frame && r.is_pedestrian ? " person" : " target") : "");
      text.pose.position.z = 2.1;
      text.scale.x = text.scale.y = 0;
      text.scale.z = 0.35;
      text.color.r = text.color.g = text.color.b = 1.0f;
      text.color.a = 1.0f;
      ma.markers.push_back(text);
      geometry_msgs::Pose p;
      p.position.x = tr.x;
      p.position.y = tr.y;
      const double heading = std::atan2(tr.vy, tr.vx);
      p.orientation.z = std::sin(heading / 2);
      p.orientation.w = std::cos(heading / 2);
      pa.poses.push_back(p);
    }
    markers_.publish(ma);
    tracks_.publish(pa);
    if (r.target_id >= 0) {
      geometry_msgs::PointStamped t;
      t.header = h;
      t.point.x = r.target_x;
      t.point.y = r.target_y;
      target_.publish(t);
      if (r.camera_frame) {
        std_msgs::Bool b;
        b.data = r.is_pedestrian;
        person_.publish(b);
      }
    }
    sensor_msgs::JointState pan;
    pan.header = h;
    pan.name = {"ptu_pan"};
    pan.position = {r.pan};
    pan_.publish(pan);
    if (r.has_pan_command) {
      sensor_msgs::JointState cmd = pan;
      cmd.position = {r.pan_command};
      pan_command_.publish(cmd);
    }
    if (r.camera_frame && r.image && image_.getNumSubscribers() > 0) {
      cv::Mat img = r.image->clone();
      for (const auto& b : r.boxes) cv::rectangle(img, b, cv::Scalar(0, 255, 0), 2);
      if (r.roi.area() > 0) cv::rectangle(img, r.roi, cv::Scalar(255, 200, 0), 1);
      if (r.target_in_view)
        cv::line(img, {int(r.predicted_column), 0}, {int(r.predicted_column), img.rows - 1},
                 r.is_pedestrian ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 255, 255), 1);
      image_.publish(cv_bridge::CvImage(h, "bgr8", img).toImageMsg());
    }
  }

  void PublishGrid(const NodeGrid& g, double t) {
    nav_msgs::OccupancyGrid out;
    out.header.stamp.fromSec(t);
    out.header.frame_id = frame_;
    out.info.map_load_time = out.header.stamp;
    out.info.resolution = g.resolution;
    out.info.width = g.width;
    out.info.height = g.height;
    out.info.origin.position.x = g.origin_x;
    out.info.origin.position.y = g.origin_y;
    out.info.origin.orientation.w = 1;
    out.data = g.data;
    grid_.publish(out);
  }

 private:
  std::string frame_;
  image_transport::ImageTransport it_;
  ros::Publisher markers_, tracks_, target_, person_, pan_command_, pan_, grid_;
  image_transport::Publisher image_;
};

}  // namespace
}  // namespace lookout::ros_node

int main(int argc, char** argv) {
  namespace ln = lookout::ros_node;
  ros::init(argc, argv, "lookout_node");
  ros::NodeHandle nh, pnh("~");
  std::string yaml;
  bool ros_camera = false;
  std::array<double, 3> mount{};
  try {
    yaml = ln::ReadConfig(pnh, &ros_camera);
    mount = ln::ConfigMount(yaml);  // validates the configuration
  } catch (const std::exception& e) {
    ROS_FATAL("lookout_node: %s", e.what());
    return 1;
  }
  const std::string odom_frame = pnh.param<std::string>("odom_frame", "odom");
  const std::string base_frame = pnh.param<std::string>("base_frame", "base_link");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ln::Inputs inputs(nh, odom_frame, base_frame, {mount[0], mount[1], mount[2]}, ros_camera);
  ln::Outputs outputs(pnh, odom_frame);
  ln::NodeHooks hooks;
  hooks.stop = [] { return !ros::ok(); };
  hooks.next_scan = [&inputs, &hooks](ln::NodeScan* s) { return inputs.NextScan(s, hooks.stop); };
  if (ros_camera) hooks.frame = [&inputs](cv::Mat* image) { return inputs.Frame(image); };
  double cycle_t = 0;
  hooks.on_cycle = [&outputs, &cycle_t](const ln::NodeCycle& c) {
    cycle_t = c.t;
    outputs.Publish(c);
  };
  hooks.grid_every_s = pnh.param("grid_every_s", 1.0);
  hooks.grid_size_m = pnh.param("grid_size_m", 20.0);
  hooks.grid_resolution_m = pnh.param("grid_resolution_m", 0.1);
  hooks.on_grid = [&outputs, &cycle_t](const ln::NodeGrid& g) { outputs.PublishGrid(g, cycle_t); };
  ROS_INFO("lookout_node: waiting for scans on %s (poses: %s, else tf %s -> %s)", nh.resolveName("scan").c_str(),
           nh.resolveName("odom").c_str(), odom_frame.c_str(), base_frame.c_str());
  try {
    std::vector<std::string> notes;
    const std::string summary = ln::RunNodeSession(yaml, hooks, &notes);
    for (const auto& n : notes) ROS_INFO("lookout_node: %s", n.c_str());
    ROS_INFO("lookout_node: summary %s", summary.c_str());
  } catch (const std::exception& e) {
    ROS_FATAL("lookout_node: %s", e.what());
    return 1;
  }
  spinner.stop();
  return 0;
}
