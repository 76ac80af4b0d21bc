#include "datasets/laser_log_reader.h"

#include <boost/iostreams/filter/gzip.hpp>
#include <boost/iostreams/filtering_stream.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "datasets/ros_bag_reader.h"

namespace lookout::datasets {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

class LineParser {
 public:
  LineParser(const std::string& name, const LaserLogReadOptions& options, LaserLog* log)
      : name_(name), options_(options), log_(log), r_(log->report) {}

  void Line(const std::string& line, int64_t number) {
    ++r_.lines;
    number_ = number;
    tokens_.clear();
    std::istringstream in(line);
    std::string t;
    while (in >> t) tokens_.push_back(t);
    if (tokens_.empty() || tokens_[0][0] == '#') {
      ++r_.ignored;
      return;
    }
    const std::string& k = tokens_[0];
    if (r_.format == LaserLogFormat::kUnknown) {
      if (k == "L" || k == "O") r_.format = LaserLogFormat::kCmu;
      else if (k.size() > 1 && std::isupper(static_cast<unsigned char>(k[0])))
        r_.format = LaserLogFormat::kCarmen;
      else if (tokens_.size() > kBreezyHeader + 1 && std::isdigit(static_cast<unsigned char>(k[0])))
        r_.format = LaserLogFormat::kBreezySlam;
    }
    bool ok = true;
    if (r_.format == LaserLogFormat::kBreezySlam) ok = BreezySlam();
    else if (r_.format == LaserLogFormat::kCmu && k == "L") ok = Cmu();
    else if (r_.format == LaserLogFormat::kCmu && k == "O") ++r_.odometry;
    else if (k == "FLASER") ok = Flaser();
    else if (k == "ROBOTLASER1") ok = RobotLaser1();
    else if (k == "ODOM") ++r_.odometry;
    else ++r_.ignored;
    if (!ok) ++r_.skipped;
  }

  void Problem(const std::string& what) {
    if (static_cast<int>(r_.problems.size()) < options_.max_problems_kept)
      r_.problems.push_back(name_ + ":" + std::to_string(number_) + ": " + what);
  }

 private:
  bool Num(size_t i, double* v) {
    if (i >= tokens_.size()) return false;
    const char* s = tokens_[i].c_str();
    char* end = nullptr;
    errno = 0;
    *v = std::strtod(s, &end);
    return end != s && *end == '\0';
  }
  bool Fail(int64_t* counter, const std::string& what) {
    ++*counter;
    Problem(what);
    return false;
  }
  bool NumOrFail(size_t i, double* v, const char* field) {
    if (Num(i, v)) return true;
    return Fail(&r_.bad_number, std::string("bad number for ") + field + " (token " +
                                    std::to_string(i + 1) + (i < tokens_.size() ? ": '" + tokens_[i] + "'" : "") + ")");
  }
  bool Count(size_t i, int64_t* n) {
    double v = 0;
    if (!NumOrFail(i, &v, "beam count")) return false;
    if (!(v >= 0 && v <= 100000 && v == std::floor(v)))
      return Fail(&r_.bad_number, "beam count " + tokens_[i] + " out of range");
    *n = static_cast<int64_t>(v);
    return true;
  }
  bool Pose(size_t i, Pose2D* p, double scale = 1.0) {
    double x, y, th;
    if (!NumOrFail(i, &x, "pose x") || !NumOrFail(i + 1, &y, "pose y") ||
        !NumOrFail(i + 2, &th, "pose theta"))
      return false;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(th))
      return Fail(&r_.bad_pose, "non-finite pose");
    *p = {x * scale, y * scale, th};
    return true;
  }
  // Reads n ranges from token `first`; `no_return(r)` decides "no return".
  template <class NoReturn>
  bool Ranges(size_t first, int64_t n, double scale, NoReturn no_return, LaserScan* s) {
    s->ranges.resize(n);
    for (int64_t i = 0; i < n; ++i) {
      double v = 0;
      if (!NumOrFail(first + i, &v, "range")) return false;
      if (std::isnan(v) || v <= 0) {
        ++r_.invalid_ranges;
        s->ranges[i] = kNaN;
      } else if (std::isinf(v) || no_return(v)) {
        if (std::isinf(v)) ++r_.invalid_ranges;
        s->ranges[i] = kInf;
      } else {
        s->ranges[i] = static_cast<float>(v * scale);
      }
    }
    return true;
  }
  void Emit(LaserScan&& s) {
    ++r_.scans;
    log_->scans.push_back(std::move(s));
  }

  bool Flaser() {
    int64_t n = 0;
    if (!Count(1, &n)) return false;
    if (static_cast<int64_t>(tokens_.size()) < n + 8)
      return Fail(&r_.beam_count_mismatch, "FLASER announces " + std::to_string(n) +
                                               " readings but the line has " +
                                               std::to_string(tokens_.size() - 2) + " values");
    LaserScan s;
    if (!Ranges(2, n, 1.0,
                [](double v) { return v >= 80.0 || v == 50.0 || (v >= 32.767 && v <= 32.768); }, &s))
      return false;
    Pose2D robot;
    if (!Pose(2 + n, &robot)) return false;
    const double fov = M_PI;
    s.start_angle = -M_PI / 2;
    s.angle_increment = (n == 180 || n == 360) ? fov / n : (n > 1 ? fov / (n - 1) : 0.0);
    s.min_range = 0.0f;
    s.max_range = kInf;
    s.robot_pose = robot;
    s.laser_pose = robot.Compose(options_.mount);
    double ts = 0;
    if (static_cast<int64_t>(tokens_.size()) > n + 8 && Num(n + 8, &ts) && std::isfinite(ts))
      s.timestamp = ts;
    Emit(std::move(s));
    return true;
  }

  bool RobotLaser1() {
    double start, fov, res, maxr, acc;
    if (!NumOrFail(2, &start, "start_angle") || !NumOrFail(3, &fov, "field_of_view") ||
        !NumOrFail(4, &res, "angular_resolution") || !NumOrFail(5, &maxr, "maximum_range") ||
        !NumOrFail(6, &acc, "accuracy"))
      return false;
    int64_t n = 0;
    if (!Count(8, &n)) return false;
    int64_t nrem = 0;
    if (static_cast<int64_t>(tokens_.size()) < 9 + n + 1 || !Count(9 + n, &nrem))
      return Fail(&r_.beam_count_mismatch,
                  "ROBOTLASER1 announces " + std::to_string(n) + " readings; the line is too short");
    const int64_t pose_at = 9 + n + 1 + nrem;
    if (static_cast<int64_t>(tokens_.size()) < pose_at + 6)
      return Fail(&r_.beam_count_mismatch, "ROBOTLASER1 line ends before its poses (announces " +
                                               std::to_string(n) + " readings, " +
                                               std::to_string(nrem) + " remissions)");
    if (!std::isfinite(start) || !std::isfinite(fov) || !(maxr > 0))
      return Fail(&r_.bad_number, "bad angles or maximum_range");
    LaserScan s;
    if (!Ranges(9, n, 1.0, [maxr](double v) { return v >= maxr; }, &s)) return false;
    Pose2D laser, robot;
    if (!Pose(pose_at, &laser) || !Pose(pose_at + 3, &robot)) return false;
    s.start_angle = start;
    // The field of view spans n readings; the resolution field agrees in good files.
    s.angle_increment = n > 1 ? fov / (n - 1) : res;
    s.min_range = 0.0f;
    s.max_range = static_cast<float>(maxr);
    s.robot_pose = robot;
    s.laser_pose = options_.apply_mount_to_robotlaser ? robot.Compose(options_.mount) : laser;
    double ts = 0;
    if (Num(pose_at + 11, &ts) && std::isfinite(ts)) s.timestamp = ts;
    Emit(std::move(s));
    return true;
  }

  bool Cmu() {
    // L x y theta xl yl thetal r1..r180 ts
    if (tokens_.size() != 188)
      return Fail(&r_.beam_count_mismatch, "CMU L record with " + std::to_string(tokens_.size() > 8 ? tokens_.size() - 8 : 0) +
                                               " readings, expected 180");
    LaserScan s;
    Pose2D robot, laser;
    if (!Pose(1, &robot, 0.01) || !Pose(4, &laser, 0.01)) return false;
    if (!Ranges(7, 180, 0.01, [](double v) { return v >= 8000.0; }, &s)) return false;
    s.start_angle = -M_PI / 2;
    s.angle_increment = M_PI / 180.0;
    s.min_range = 0.0f;
    s.max_range = kInf;
    s.robot_pose = robot;
    s.laser_pose = laser;
    double ts = 0;
    if (Num(187, &ts) && std::isfinite(ts)) s.timestamp = ts;
    Emit(std::move(s));
    return true;
  }

  // BreezySLAM: time_us, unused, left ticks, right ticks, 20 unused, r1..rn (mm), trailing.
  static constexpr size_t kBreezyHeader = 24;
  bool BreezySlam() {
    if (tokens_.size() < kBreezyHeader + 2)
      return Fail(&r_.beam_count_mismatch, "BreezySLAM line with " + std::to_string(tokens_.size()) +
                                               " fields, expected the 24 of its header, the ranges and one more");
    const int64_t n = static_cast<int64_t>(tokens_.size() - kBreezyHeader - 1);
    if (breezy_beams_ >= 0 && n != breezy_beams_)
      return Fail(&r_.beam_count_mismatch, "BreezySLAM line with " + std::to_string(n) + " ranges, the first had " +
                                               std::to_string(breezy_beams_));
    double t = 0, left = 0, right = 0;
    if (!NumOrFail(0, &t, "time") || !NumOrFail(2, &left, "left odometer") || !NumOrFail(3, &right, "right odometer"))
      return false;
    if (!std::isfinite(t) || !std::isfinite(left) || !std::isfinite(right))
      return Fail(&r_.bad_number, "non-finite time or odometer");
    LaserScan s;
    const double max_range = options_.breezyslam_max_range_m;
    if (!Ranges(kBreezyHeader, n, 0.001, [max_range](double v) { return v * 0.001 >= max_range; }, &s)) return false;
    for (float& r : s.ranges)
      if (r < 0.02f) r = kNaN, ++r_.invalid_ranges;  // URG error codes 1..19
    breezy_beams_ = n;
    // Differential drive from the odometers' increments (the first line sets them).
    if (breezy_started_) {
      const double per_tick = 2 * M_PI * options_.breezyslam_wheel_radius_m / options_.breezyslam_ticks_per_turn;
      const double dl = (left - breezy_left_) * per_tick, dr = (right - breezy_right_) * per_tick;
      const double d = 0.5 * (dl + dr), dtheta = (dr - dl) / (2 * options_.breezyslam_half_axle_m);
      const double mid = breezy_pose_.theta + 0.5 * dtheta;
      const Pose2D next{breezy_pose_.x + d * std::cos(mid), breezy_pose_.y + d * std::sin(mid),
                        std::remainder(breezy_pose_.theta + dtheta, 2 * M_PI)};
      if (!std::isfinite(next.x) || !std::isfinite(next.y) || !std::isfinite(next.theta))
        return Fail(&r_.bad_pose, "odometers give a non-finite pose");
      breezy_pose_ = next;
    }
    breezy_started_ = true;
    breezy_left_ = left;
    breezy_right_ = right;
    ++r_.odometry;
    const double step = 2 * M_PI / 1024;  // the URG-04LX's angular step
    s.angle_increment = step;
    s.start_angle = -0.5 * static_cast<double>(n - 1) * step;
    s.min_range = 0.0f;
    s.max_range = static_cast<float>(max_range);
    s.robot_pose = breezy_pose_;
    s.laser_pose = breezy_pose_.Compose(options_.mount);
    s.timestamp = t * 1e-6;
    Emit(std::move(s));
    return true;
  }
  int64_t breezy_beams_ = -1;
  bool breezy_started_ = false;
  double breezy_left_ = 0, breezy_right_ = 0;
  Pose2D breezy_pose_;

  const std::string name_;  // a copy: callers pass path.string(), a temporary
  const LaserLogReadOptions& options_;
  LaserLog* log_;
  LaserLogReport& r_;
  std::vector<std::string> tokens_;
  int64_t number_ = 0;
};

void ReadLines(std::istream& in, const std::string& name, LineParser& parser, LaserLogReport& r) {
  std::string line;
  int64_t n = 0;
  try {
    while (std::getline(in, line)) {
      ++n;
      if (in.eof() && !line.empty() && r.format != LaserLogFormat::kUnknown) {
        // The last line has no newline: a cut-off file. Parse it (the counts tell).
        r.truncated = true;
        parser.Problem("file ends without a newline (truncated?)");
      }
      parser.Line(line, n);
    }
  } catch (const std::exception& e) {
    r.truncated = true;
    parser.Problem(std::string("read error, file truncated or corrupt: ") + e.what());
  }
}

}  // namespace

std::string LaserLogReport::Summary() const {
  std::ostringstream s;
  if (format == LaserLogFormat::kRosBag) {
    s << scans << " scans (ROS bag, " << lines << " records), " << ignored << " messages of other topics, "
      << skipped << " records skipped, " << invalid_ranges << " NaN/inf/non-positive readings"
      << (truncated ? ", TRUNCATED" : "");
    if (!poses.empty()) s << ", poses from " << poses;
    if (!mount_from.empty()) s << ", mount from " << mount_from;
    if (outside_poses) s << ", " << outside_poses << " scans outside the poses' time span dropped";
    return s.str();
  }
  s << scans << " scans, " << odometry << " odometry records, " << skipped << " lines skipped"
    << " (bad number " << bad_number << ", beam count mismatch " << beam_count_mismatch
    << ", bad pose " << bad_pose << "), " << invalid_ranges << " NaN/inf/non-positive readings"
    << (truncated ? ", TRUNCATED" : "");
  return s.str();
}

LaserLog ParseLaserLog(std::istream& in, const std::string& name, const LaserLogReadOptions& options) {
  LaserLog log;
  LineParser parser(name, options, &log);
  ReadLines(in, name, parser, log.report);
  if (log.report.format == LaserLogFormat::kUnknown)
    throw std::runtime_error(name + ": no FLASER, ROBOTLASER1, CMU L/O or BreezySLAM record found");
  return log;
}

LaserLog ReadLaserLog(const std::filesystem::path& path, const LaserLogReadOptions& options) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path.string() + ": cannot open laser log");
  // The format from the first bytes: a ROS bag's "#ROSBAG V" line, gzip's 1f 8b, or text.
  char magic[9] = {};
  file.read(magic, sizeof magic);
  if (StartsLikeRosBag(std::string_view(magic, static_cast<size_t>(file.gcount()))))
    return ReadRosBagLaserScans(path, options).log;
  file.clear();
  file.seekg(0);
  if (static_cast<unsigned char>(magic[0]) == 0x1f && static_cast<unsigned char>(magic[1]) == 0x8b) {
    boost::iostreams::filtering_istream in;
    in.push(boost::iostreams::gzip_decompressor());
    in.push(file);
    // filtering_istream reports decompression errors as exceptions only when asked.
    in.exceptions(std::ios::badbit);
    LaserLog log;
    LineParser parser(path.string(), options, &log);
    ReadLines(in, path.string(), parser, log.report);
    if (log.report.format == LaserLogFormat::kUnknown)
      throw std::runtime_error(path.string() + ": no FLASER, ROBOTLASER1, CMU L/O or BreezySLAM record found" +
                               (log.report.truncated ? " (broken gzip stream)" : ""));
    return log;
  }
  return ParseLaserLog(file, path.string(), options);
}

}  // namespace lookout::datasets
