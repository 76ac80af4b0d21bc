#include "datasets/laser_log_writer.h"

#include <boost/iostreams/filter/gzip.hpp>
#include <boost/iostreams/filtering_stream.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/atomic_file.h"

namespace lookout::datasets {

std::string FormatRobotLaser1(const LaserScan& s, const std::string& host) {
  std::string out;
  out.reserve(s.ranges.size() * 7 + 256);
  char buf[256];
  const double fov = s.angle_increment * (s.ranges.empty() ? 0 : s.ranges.size() - 1);
  std::snprintf(buf, sizeof buf, "ROBOTLASER1 0 %.6f %.6f %.6f %.3f 0.01 0 %zu", s.start_angle, fov,
                s.angle_increment, static_cast<double>(s.max_range), s.ranges.size());
  out += buf;
  for (size_t i = 0; i < s.ranges.size(); ++i) {
    const BeamKind k = s.Kind(i);
    const double r = k == BeamKind::kHit ? s.ranges[i]
                     : k == BeamKind::kNoReturn ? s.max_range : 0.0;
    std::snprintf(buf, sizeof buf, " %.3f", r);
    out += buf;
  }
  std::snprintf(buf, sizeof buf,
                " 0 %.4f %.4f %.6f %.4f %.4f %.6f 0 0 0 0 0 %.6f %s %.6f", s.laser_pose.x,
                s.laser_pose.y, s.laser_pose.theta, s.robot_pose.x, s.robot_pose.y,
                s.robot_pose.theta, s.timestamp, host.c_str(), s.timestamp);
  out += buf;
  return out;
}

void WriteRobotLaser1Log(const std::filesystem::path& path, const std::vector<LaserScan>& scans,
                         bool gzip, const std::string& comment) {
  std::string text =
      "# ROBOTLASER1 laser_type start_angle field_of_view angular_resolution maximum_range "
      "accuracy remission_mode num_readings [ranges] num_remissions [remissions] laser_x "
      "laser_y laser_theta robot_x robot_y robot_theta tv rv forward_safety_dist "
      "side_safety_dist turn_axis timestamp hostname logger_timestamp\n"
      "# ranges: no return written as maximum_range; invalid as 0.0. Poses in metres/radians.\n";
  if (!comment.empty()) text += "# " + comment + "\n";
  for (const auto& s : scans) {
    text += FormatRobotLaser1(s);
    text += '\n';
  }
  WriteFileAtomically(path, [&](std::ostream& out) {
    if (!gzip) {
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
      return;
    }
    boost::iostreams::filtering_ostream z;
    z.push(boost::iostreams::gzip_compressor());
    z.push(out);
    z.write(text.data(), static_cast<std::streamsize>(text.size()));
    z.reset();  // flushes the gzip trailer into `out`
  });
}

}  // namespace lookout::datasets
