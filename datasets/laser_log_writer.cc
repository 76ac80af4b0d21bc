#include "datasets/laser_log_writer.h"

#include <boost/iostreams/filter/gzip.hpp>
#include <boost/iostreams/filtering_stream.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/atomic_file.h"
#include "common/shortest_number.h"

namespace lookout::datasets {

namespace {

void AppendExact(std::string* out, double v) {
  out->push_back(' ');
  *out += ShortestText(v);
}

// The reader takes the increment as field_of_view / (n - 1). The product increment * (n - 1),
// rounded, does not always divide back to the same double, so look a few ulps either side
// for one that does (there is one for every increment tried in the tests).
double FieldOfView(double increment, size_t n) {
  if (n < 2) return 0.0;
  const double steps = static_cast<double>(n - 1);
  const double nominal = increment * steps;
  double lo = nominal, hi = nominal;
  for (int k = 0; k < 8; ++k) {
    if (lo / steps == increment) return lo;
    if (hi / steps == increment) return hi;
    lo = std::nextafter(lo, -HUGE_VAL);
    hi = std::nextafter(hi, HUGE_VAL);
  }
  return nominal;
}

}  // namespace

std::string FormatRobotLaser1(const LaserScan& s, const std::string& host) {
  std::string out;
  out.reserve(s.ranges.size() * 7 + 320);
  out += "ROBOTLASER1 0";
  AppendExact(&out, s.start_angle);
  AppendExact(&out, FieldOfView(s.angle_increment, s.ranges.size()));
  AppendExact(&out, s.angle_increment);
  AppendExact(&out, static_cast<double>(s.max_range));
  out += " 0.01 0 " + std::to_string(s.ranges.size());
  char buf[64];
  for (size_t i = 0; i < s.ranges.size(); ++i) {
    const BeamKind k = s.Kind(i);
    if (k == BeamKind::kNoReturn) {
      // Exactly the maximum range written above: a maximum range between two millimetres
      // must not round a no-return below itself.
      AppendExact(&out, static_cast<double>(s.max_range));
      continue;
    }
    std::snprintf(buf, sizeof buf, " %.3f", k == BeamKind::kHit ? static_cast<double>(s.ranges[i]) : 0.0);
    out += buf;
  }
  out += " 0";
  for (const Pose2D* p : {&s.laser_pose, &s.robot_pose}) {
    AppendExact(&out, p->x);
    AppendExact(&out, p->y);
    AppendExact(&out, p->theta);
  }
  out += " 0 0 0 0 0";
  AppendExact(&out, s.timestamp);
  out += ' ' + host;
  AppendExact(&out, s.timestamp);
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
