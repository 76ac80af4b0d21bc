#include "datasets/ros_bag_reader.h"

#include <boost/iostreams/copy.hpp>
#include <boost/iostreams/device/array.hpp>
#include <boost/iostreams/device/back_inserter.hpp>
#include <boost/iostreams/device/mapped_file.hpp>
#include <boost/iostreams/filter/bzip2.hpp>
#include <boost/iostreams/filtering_stream.hpp>
#include <lz4frame.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string_view>

namespace lookout::datasets {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr size_t kMagicSize = sizeof(kMagic) - 1;
enum Op : uint8_t { kMessage = 0x02, kBagHeader = 0x03, kIndex = 0x04, kChunk = 0x05, kChunkInfo = 0x06, kConnection = 0x07 };

uint32_t U32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);  // bags are little-endian, as is every target of this project
  return v;
}

// name=value fields of a record header (or of a connection record's data).
using Fields = std::map<std::string, std::string>;

std::optional<Fields> ParseFields(const char* p, size_t n) {
  Fields f;
  size_t i = 0;
  while (i < n) {
    if (n - i < 4) return std::nullopt;
    const uint32_t len = U32(p + i);
    i += 4;
    if (len > n - i) return std::nullopt;
    const char* eq = static_cast<const char*>(std::memchr(p + i, '=', len));
    if (!eq) return std::nullopt;
    f.emplace(std::string(p + i, eq), std::string(eq + 1, p + i + len));
    i += len;
  }
  return f;
}

// A LaserScan's bytes, read front to back with bounds checks.
class Cursor {
 public:
  Cursor(const char* p, size_t n) : p_(p), n_(n) {}
  bool U32(uint32_t* v) {
    if (n_ - i_ < 4) return false;
    *v = lookout::datasets::U32(p_ + i_);
    i_ += 4;
    return true;
  }
  bool F32(float* v) {
    if (n_ - i_ < 4) return false;
    std::memcpy(v, p_ + i_, 4);
    i_ += 4;
    return true;
  }
  bool Skip(size_t k) {
    if (n_ - i_ < k) return false;
    i_ += k;
    return true;
  }
  bool F64(double* v) {
    if (n_ - i_ < 8) return false;
    std::memcpy(v, p_ + i_, 8);
    i_ += 8;
    return true;
  }
  bool String(std::string* v) {
    uint32_t len;
    if (!U32(&len) || n_ - i_ < len) return false;
    v->assign(p_ + i_, len);
    i_ += len;
    return true;
  }
  // std_msgs/Header: seq, stamp, frame_id (a leading '/', old tf's, is dropped).
  bool Header(double* stamp, std::string* frame) {
    uint32_t seq, sec, nsec;
    if (!U32(&seq) || !U32(&sec) || !U32(&nsec) || !String(frame)) return false;
    *stamp = sec + 1e-9 * nsec;
    if (!frame->empty() && frame->front() == '/') frame->erase(0, 1);
    return true;
  }
  // geometry_msgs Point/Vector3 then Quaternion, as a planar pose (yaw of the rotation).
  bool PlanarPose(Pose2D* pose) {
    double x, y, z, qx, qy, qz, qw;
    if (!F64(&x) || !F64(&y) || !F64(&z) || !F64(&qx) || !F64(&qy) || !F64(&qz) || !F64(&qw)) return false;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(qx) || !std::isfinite(qy) || !std::isfinite(qz) ||
        !std::isfinite(qw))
      return false;
    pose->x = x;
    pose->y = y;
    pose->theta = std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
    return true;
  }
  bool Floats(uint32_t count, std::vector<float>* out) {
    if ((n_ - i_) / 4 < count) return false;
    out->resize(count);
    // An empty vector's data() may be null, and memcpy to null is undefined even for 0
    // bytes (UBSan; found by the ros_bag fuzzer: a LaserScan with no ranges).
    if (count > 0) std::memcpy(out->data(), p_ + i_, size_t(count) * 4);
    i_ += size_t(count) * 4;
    return true;
  }

 private:
  const char* p_;
  size_t n_, i_ = 0;
};

struct StampedPose {
  double t = 0;
  Pose2D pose;
};
struct OdometrySeries {
  std::string child;  // child_frame_id of the first message: the robot's base frame
  std::vector<StampedPose> poses;
};

class BagParser {
 public:
  BagParser(std::string name, const LaserLogReadOptions& options) : name_(std::move(name)), options_(options) {
    log_.report.format = LaserLogFormat::kRosBag;
  }

  // The whole file, mapped: records are read in place, and a damaged stretch can be
  // stepped over to the next record.
  void Read(const char* b, size_t n) {
    if (!StartsLikeRosBag(std::string_view(b, n)))
      throw std::runtime_error(name_ + ": not a ROS bag (no '#ROSBAG V' line)");
    if (n < kMagicSize || std::memcmp(b, kMagic, kMagicSize) != 0)
      throw std::runtime_error(name_ + ": ROS bag version " + std::string(b + 9, std::min<size_t>(3, n - 9)) +
                               " is not supported (only 2.0; `rosbag fix` converts older ones)");
    size_t p = kMagicSize;
    while (p < n) {
      if (index_pos_ > 0 && p >= index_pos_) break;  // the index: nothing new past it
      RecordView r;
      if (!RecordAt(b, n, p, &r)) {
        // A cut-off file, or bytes lost or damaged: go on from the next record that
        // parses, if there is one.
        const size_t q = NextRecord(b, n, p + 1);
        if (q == n) {
          Problem(p, "the file ends inside a record or is damaged from here (" + std::to_string(n - p) +
                         " bytes not read)");
          log_.report.truncated = true;
          break;
        }
        ++log_.report.skipped;
        Problem(p, "damaged record: " + std::to_string(q - p) + " bytes skipped to the next record, at byte " +
                       std::to_string(q));
        p = q;
        continue;
      }
      ++log_.report.lines;
      if (r.op == kBagHeader) {
        const auto it = r.fields.find("index_pos");
        if (it != r.fields.end() && it->second.size() == 8) std::memcpy(&index_pos_, it->second.data(), 8);
      } else if (r.op == kChunk) {
        Chunk(p, r.fields, std::string_view(r.data, r.data_size));
      } else {
        Record(p, r.op, r.fields, std::string_view(r.data, r.data_size));
      }
      p = r.end;
    }
  }

  RosBagLaserLog Finish() {
    RosBagLaserLog out;
    std::vector<std::string> laser;
    for (const auto& t : topics_) {
      out.topics.push_back(t);
      if (t.type == "sensor_msgs/LaserScan") laser.push_back(t.name);
    }
    auto list = [&] {
      std::string s;
      for (const auto& t : topics_)
        if (t.type == "sensor_msgs/LaserScan") s += (s.empty() ? "" : ", ") + t.name + " (" + std::to_string(t.messages) + ")";
      return s.empty() ? std::string("none") : s;
    };
    std::string topic = options_.ros_topic;
    if (topic.empty()) {
      if (laser.size() != 1)
        throw std::runtime_error(name_ + ": " + (laser.empty() ? "no sensor_msgs/LaserScan topic" : "several LaserScan topics: " + list()) +
                                 (laser.empty() ? "" : "; choose one (--topic)"));
      topic = laser.front();
    }
    auto it = scans_.find(topic);
    if (it == scans_.end() || it->second.empty())
      throw std::runtime_error(name_ + ": no LaserScan messages on topic '" + topic + "' (LaserScan topics: " + list() + ")");
    out.topic = topic;
    out.log = std::move(log_);
    out.log.scans = std::move(it->second);
    ApplyPoses(topic, &out.log);
    out.log.report.scans = static_cast<int64_t>(out.log.scans.size());
    // Messages of the other topics were read but are not this log's.
    for (const auto& t : topics_)
      if (t.name != topic) out.log.report.ignored += t.messages;
    return out;
  }

 private:
  struct RecordView {
    Fields fields;
    uint8_t op = 0;
    const char* data = nullptr;
    size_t data_size = 0;
    size_t end = 0;  // offset just past the record
  };

  // The record at offset p of b[0, n), when its lengths fit and its header parses with
  // a known op.
  static bool RecordAt(const char* b, size_t n, size_t p, RecordView* r) {
    if (n - p < 4) return false;
    const uint32_t hl = U32(b + p);
    if (hl > n - p - 4 || n - p - 4 - hl < 4) return false;
    const uint32_t dl = U32(b + p + 4 + hl);
    if (dl > n - p - 8 - hl) return false;
    auto f = ParseFields(b + p + 4, hl);
    if (!f) return false;
    const auto op = f->find("op");
    if (op == f->end() || op->second.size() != 1) return false;
    r->op = static_cast<uint8_t>(op->second[0]);
    if (r->op < kMessage || r->op > kConnection) return false;
    r->fields = std::move(*f);
    r->data = b + p + 8 + hl;
    r->data_size = dl;
    r->end = p + 8 + size_t(hl) + dl;
    return true;
  }

  // The first offset >= p where a record parses (n: none). Headers are short: a length
  // word over 64 KiB is not a header's.
  static size_t NextRecord(const char* b, size_t n, size_t p) {
    RecordView r;
    for (; p + 8 <= n; ++p) {
      const uint32_t hl = U32(b + p);
      if (hl < 8 || hl > (1u << 16)) continue;
      if (RecordAt(b, n, p, &r)) return p;
    }
    return n;
  }

  void Chunk(uint64_t at, const Fields& fields, std::string_view data) {
    const auto c = fields.find("compression");
    const std::string compression = c == fields.end() ? "none" : c->second;
    uint32_t size = 0;
    if (const auto s = fields.find("size"); s != fields.end() && s->second.size() == 4) size = U32(s->second.data());
    // An uncompressed chunk is read in place (the mapped file); others are decompressed.
    std::string decompressed;
    std::string_view plain = data;
    try {
      if (compression == "bz2") {
        boost::iostreams::filtering_istream in;
        in.push(boost::iostreams::bzip2_decompressor());
        in.push(boost::iostreams::array_source(data.data(), data.size()));
        decompressed.reserve(size);
        boost::iostreams::copy(in, boost::iostreams::back_inserter(decompressed));
        plain = decompressed;
      } else if (compression == "lz4") {
        decompressed = Lz4(data, size);
        plain = decompressed;
      } else if (compression != "none") {
        ++log_.report.skipped;
        Problem(at, "chunk compression '" + compression + "' is not supported (none, bz2, lz4); chunk skipped");
        return;
      }
    } catch (const std::exception& e) {
      ++log_.report.skipped;
      Problem(at, compression + " chunk does not decompress (" + e.what() + "); chunk skipped");
      return;
    }
    if (size != 0 && plain.size() != size) {
      ++log_.report.skipped;
      Problem(at, compression + " chunk holds " + std::to_string(plain.size()) + " bytes, its header says " +
                      std::to_string(size) + "; chunk skipped");
      return;
    }
    // The records inside, parsed like the file's (problems name the chunk's offset).
    size_t i = 0;
    RecordView r;
    while (i < plain.size() && RecordAt(plain.data(), plain.size(), i, &r)) {
      ++log_.report.lines;
      Record(at, r.op, r.fields, std::string_view(r.data, r.data_size));
      i = r.end;
    }
    if (i != plain.size()) {
      ++log_.report.skipped;
      Problem(at, "chunk ends in a broken record (" + std::to_string(plain.size() - i) + " bytes not read)");
    }
  }

  static std::string Lz4(std::string_view data, uint32_t size) {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw std::runtime_error("lz4 context");
    std::string out(size, '\0');
    size_t out_at = 0, in_at = 0, hint = 1;
    while (hint != 0 && in_at < data.size()) {
      size_t out_n = out.size() - out_at, in_n = data.size() - in_at;
      hint = LZ4F_decompress(ctx, out.data() + out_at, &out_n, data.data() + in_at, &in_n, nullptr);
      if (LZ4F_isError(hint)) {
        const std::string why = LZ4F_getErrorName(hint);
        LZ4F_freeDecompressionContext(ctx);
        throw std::runtime_error("lz4: " + why);
      }
      out_at += out_n;
      in_at += in_n;
      if (out_n == 0 && in_n == 0) break;  // no progress: the output is full
    }
    LZ4F_freeDecompressionContext(ctx);
    if (hint != 0) throw std::runtime_error("lz4 frame incomplete");
    out.resize(out_at);
    return out;
  }

  void Record(uint64_t at, uint8_t op, const Fields& fields, std::string_view data) {
    if (op == kConnection) {
      Connection(at, fields, data);
    } else if (op == kMessage) {
      Message(at, fields, data);
    } else if (op != kIndex && op != kChunkInfo && op != kBagHeader) {
      ++log_.report.ignored;
    }
  }

  void Connection(uint64_t at, const Fields& fields, std::string_view data) {
    const auto c = fields.find("conn");
    const auto t = fields.find("topic");
    const auto d = ParseFields(data.data(), data.size());
    if (c == fields.end() || c->second.size() != 4 || t == fields.end() || !d) {
      ++log_.report.skipped;
      Problem(at, "connection record does not parse");
      return;
    }
    const uint32_t conn = U32(c->second.data());
    const auto type = d->find("type");
    conns_[conn] = {t->second, type == d->end() ? std::string() : type->second};
    for (const auto& topic : topics_)
      if (topic.name == t->second) return;
    topics_.push_back({t->second, conns_[conn].type, 0});
  }

  void Message(uint64_t at, const Fields& fields, std::string_view data) {
    const auto c = fields.find("conn");
    if (c == fields.end() || c->second.size() != 4) {
      ++log_.report.skipped;
      Problem(at, "message record without a connection id");
      return;
    }
    const auto conn = conns_.find(U32(c->second.data()));
    if (conn == conns_.end()) {
      ++log_.report.skipped;
      Problem(at, "message on connection " + std::to_string(U32(c->second.data())) + " before its connection record");
      return;
    }
    for (auto& t : topics_)
      if (t.name == conn->second.topic) ++t.messages;
    double record_time = 0;
    if (const auto t = fields.find("time"); t != fields.end() && t->second.size() == 8)
      record_time = U32(t->second.data()) + 1e-9 * U32(t->second.data() + 4);
    const std::string& type = conn->second.type;
    if (type == "nav_msgs/Odometry") return Odometry(at, conn->second.topic, data, record_time);
    if (type == "tf2_msgs/TFMessage" || type == "tf/tfMessage")
      return Transforms(at, conn->second.topic, data, record_time);
    if (type != "sensor_msgs/LaserScan") return;
    // Only the chosen topic is kept when one was named (a multi-laser bag's others cost
    // memory for nothing).
    if (!options_.ros_topic.empty() && conn->second.topic != options_.ros_topic) return;
    lookout::LaserScan s;
    std::string frame;
    if (!LaserScan(data, record_time, &s, &frame)) {
      ++log_.report.skipped;
      Problem(at, "message on " + conn->second.topic + " does not parse as a sensor_msgs/LaserScan (" +
                      std::to_string(data.size()) + " bytes)");
      return;
    }
    for (float r : s.ranges) log_.report.invalid_ranges += !(std::isfinite(r) && r > 0);
    if (laser_frames_[conn->second.topic].empty()) laser_frames_[conn->second.topic] = frame;
    scans_[conn->second.topic].push_back(std::move(s));
  }

  void Odometry(uint64_t at, const std::string& topic, std::string_view data, double record_time) {
    Cursor cur(data.data(), data.size());
    StampedPose p;
    std::string frame, child;
    if (!cur.Header(&p.t, &frame) || !cur.String(&child) || !cur.PlanarPose(&p.pose)) {
      ++log_.report.skipped;
      Problem(at, "message on " + topic + " does not parse as a nav_msgs/Odometry (" + std::to_string(data.size()) +
                      " bytes)");
      return;
    }
    if (p.t == 0) p.t = record_time;
    if (!child.empty() && child.front() == '/') child.erase(0, 1);
    OdometrySeries& o = odometry_[topic];
    if (o.child.empty()) o.child = child;
    o.poses.push_back(p);
  }

  void Transforms(uint64_t at, const std::string& topic, std::string_view data, double record_time) {
    Cursor cur(data.data(), data.size());
    uint32_t n = 0;
    bool ok = cur.U32(&n);
    for (uint32_t i = 0; ok && i < n; ++i) {
      StampedPose p;
      std::string parent, child;
      ok = cur.Header(&p.t, &parent) && cur.String(&child) && cur.PlanarPose(&p.pose);
      if (!ok) break;
      if (p.t == 0) p.t = record_time;
      if (!child.empty() && child.front() == '/') child.erase(0, 1);
      if (topic == "/tf_static") static_tf_[child] = {parent, p.pose};
      else tf_[{parent, child}].push_back(p);
    }
    if (!ok) {
      ++log_.report.skipped;
      Problem(at, "message on " + topic + " does not parse as a tf2_msgs/TFMessage (" + std::to_string(data.size()) +
                      " bytes)");
    }
  }

  // The robot poses (odometry or /tf) and the laser mount (options, or the bag's tf) on
  // the chosen topic's scans; see the header.
  void ApplyPoses(const std::string& topic, LaserLog* log) {
    const std::string mode = options_.ros_pose.empty() ? "auto" : options_.ros_pose;
    if (mode != "auto" && mode != "odom" && mode != "tf" && mode != "none")
      throw std::invalid_argument("pose source '" + mode + "': expected auto, odom, tf or none");
    std::string base = options_.ros_base_frame;
    const std::vector<StampedPose>* series = nullptr;
    LaserLogReport& report = log->report;
    if (mode == "auto" || mode == "odom") {
      const OdometrySeries* odom = nullptr;
      std::string odom_topic = options_.ros_odom_topic;
      if (!odom_topic.empty()) {
        const auto it = odometry_.find(odom_topic);
        if (it == odometry_.end() || it->second.poses.empty())
          throw std::runtime_error(name_ + ": no nav_msgs/Odometry messages on topic '" + odom_topic + "'");
        odom = &it->second;
      } else if (odometry_.size() == 1) {
        odom_topic = odometry_.begin()->first;
        odom = &odometry_.begin()->second;
      } else if (odometry_.size() > 1) {
        std::string list;
        for (const auto& [t, o] : odometry_) list += (list.empty() ? "" : ", ") + t;
        throw std::runtime_error(name_ + ": several nav_msgs/Odometry topics: " + list + "; choose one (--odom-topic)");
      }
      if (odom) {
        series = &odom->poses;
        if (!odom->child.empty()) base = odom->child;
        report.poses = odom_topic + " (nav_msgs/Odometry)";
      } else if (mode == "odom") {
        throw std::runtime_error(name_ + ": no nav_msgs/Odometry topic (the robot poses; --pose-source tf or none)");
      }
    }
    if (!series && (mode == "auto" || mode == "tf")) {
      const auto it = tf_.find({options_.ros_odom_frame, base});
      if (it != tf_.end() && !it->second.empty()) {
        series = &it->second;
        report.poses = "/tf " + options_.ros_odom_frame + " -> " + base;
      } else if (mode == "tf") {
        throw std::runtime_error(name_ + ": no /tf transform " + options_.ros_odom_frame + " -> " + base +
                                 " (the robot poses)");
      }
    }
    // The mount: the options' unless they are the identity, then the bag's tf from the
    // base frame to the scans' frame (static transforms, else the latest of /tf).
    Pose2D mount = options_.mount;
    const std::string& laser_frame = laser_frames_[topic];
    if (mount.x == 0 && mount.y == 0 && mount.theta == 0 && !laser_frame.empty() && laser_frame != base) {
      Pose2D m;
      std::string frame = laser_frame;
      for (int hop = 0; hop < 16 && frame != base; ++hop) {
        std::string parent;
        Pose2D step;
        if (const auto st = static_tf_.find(frame); st != static_tf_.end()) {
          parent = st->second.first;
          step = st->second.second;
        } else {
          for (const auto& [edge, poses] : tf_)
            if (edge.second == frame && !poses.empty()) {
              parent = edge.first;
              step = poses.back().pose;
            }
        }
        if (parent.empty() || parent == options_.ros_odom_frame) break;
        m = step.Compose(m);
        frame = parent;
      }
      if (frame == base) {
        mount = m;
        report.mount_from = "tf " + base + " -> " + laser_frame;
      }
    }
    std::vector<lookout::LaserScan> kept;
    kept.reserve(log->scans.size());
    std::vector<StampedPose> sorted;
    if (series) {
      sorted = *series;
      std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
    }
    for (auto& scan : log->scans) {
      scan.robot_pose = {0, 0, 0};
      if (series && !PoseAt(sorted, scan.timestamp, &scan.robot_pose)) {
        ++report.outside_poses;
        continue;
      }
      scan.laser_pose = scan.robot_pose.Compose(mount);
      kept.push_back(std::move(scan));
    }
    log->scans = std::move(kept);
    if (log->scans.empty())
      throw std::runtime_error(name_ + ": no LaserScan on topic '" + topic + "' falls within the time span of the poses (" +
                               report.poses + ")");
  }

  // The pose at time t, linear between the two poses around it (theta along the shorter
  // way); at an end, the end's pose when it is at most kPoseEndSlack_s away.
  static constexpr double kPoseEndSlack_s = 0.1;
  static bool PoseAt(const std::vector<StampedPose>& poses, double t, Pose2D* out) {
    const auto it = std::lower_bound(poses.begin(), poses.end(), t, [](const StampedPose& p, double v) { return p.t < v; });
    if (it == poses.end()) {
      if (t - poses.back().t > kPoseEndSlack_s) return false;
      *out = poses.back().pose;
      return true;
    }
    if (it->t == t || it == poses.begin()) {
      if (it->t - t > kPoseEndSlack_s) return false;
      *out = it->pose;
      return true;
    }
    const StampedPose& a = *(it - 1);
    const StampedPose& b = *it;
    const double f = (t - a.t) / (b.t - a.t);
    out->x = a.pose.x + f * (b.pose.x - a.pose.x);
    out->y = a.pose.y + f * (b.pose.y - a.pose.y);
    out->theta = Pose2D::NormalizeAngle(a.pose.theta + f * Pose2D::NormalizeAngle(b.pose.theta - a.pose.theta));
    return true;
  }

  bool LaserScan(std::string_view data, double record_time, lookout::LaserScan* s, std::string* frame) const {
    Cursor cur(data.data(), data.size());
    uint32_t seq, sec, nsec, n, m;
    float angle_min, angle_max, increment, time_increment, scan_time, range_min, range_max;
    if (!cur.U32(&seq) || !cur.U32(&sec) || !cur.U32(&nsec) || !cur.String(frame)) return false;
    if (!frame->empty() && frame->front() == '/') frame->erase(0, 1);
    if (!cur.F32(&angle_min) || !cur.F32(&angle_max) || !cur.F32(&increment) || !cur.F32(&time_increment) ||
        !cur.F32(&scan_time) || !cur.F32(&range_min) || !cur.F32(&range_max))
      return false;
    if (!cur.U32(&n) || !cur.Floats(n, &s->ranges) || !cur.U32(&m) || !cur.Skip(size_t(m) * 4)) return false;
    if (!std::isfinite(angle_min) || !std::isfinite(increment) || n == 0) return false;
    s->timestamp = (sec != 0 || nsec != 0) ? sec + 1e-9 * nsec : record_time;
    s->start_angle = angle_min;
    s->angle_increment = increment;
    s->min_range = std::isfinite(range_min) && range_min > 0 ? range_min : 0.0f;
    s->max_range = std::isfinite(range_max) && range_max > 0 ? range_max : 0.0f;
    s->robot_pose = {0, 0, 0};
    s->laser_pose = options_.mount;
    return true;
  }

  void Problem(uint64_t at, const std::string& what) {
    if (static_cast<int>(log_.report.problems.size()) < options_.max_problems_kept)
      log_.report.problems.push_back(name_ + ": byte " + std::to_string(at) + ": " + what);
  }

  struct Conn {
    std::string topic, type;
  };
  std::string name_;
  const LaserLogReadOptions& options_;
  LaserLog log_;
  uint64_t index_pos_ = 0;
  std::map<uint32_t, Conn> conns_;
  std::vector<RosBagTopic> topics_;
  std::map<std::string, std::vector<lookout::LaserScan>> scans_;
  std::map<std::string, std::string> laser_frames_;  // topic -> frame_id of its first scan
  std::map<std::string, OdometrySeries> odometry_;   // topic -> its poses
  std::map<std::pair<std::string, std::string>, std::vector<StampedPose>> tf_;  // (parent, child) on /tf
  std::map<std::string, std::pair<std::string, Pose2D>> static_tf_;  // child -> (parent, pose) on /tf_static
};

}  // namespace

bool StartsLikeRosBag(std::string_view head) { return head.substr(0, 9) == "#ROSBAG V"; }

bool IsRosBag(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  char head[9];
  f.read(head, sizeof head);
  return StartsLikeRosBag(std::string_view(head, static_cast<size_t>(f.gcount())));
}

RosBagLaserLog ReadRosBagLaserScans(const std::filesystem::path& path, const LaserLogReadOptions& options) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot open ROS bag (" + ec.message() + ")");
  BagParser parser(path.string(), options);
  if (size == 0) {
    parser.Read("", 0);  // throws: not a bag
  } else {
    boost::iostreams::mapped_file_source file;
    try {
      file.open(path.string());
    } catch (const std::exception& e) {
      throw std::runtime_error(path.string() + ": cannot open ROS bag (" + e.what() + ")");
    }
    parser.Read(file.data(), file.size());
  }
  return parser.Finish();
}

}  // namespace lookout::datasets
