#include "datasets/laser_ground_truth.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lookout::datasets {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool ParseDouble(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && std::isfinite(*v);
}

}  // namespace

GroundTruth ReadGroundTruthCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open ground-truth CSV");
  GroundTruth gt;
  std::string line;
  int64_t n = 0;
  std::vector<std::string> header;
  int c_scan = -1, c_x = -1, c_y = -1, c_id = -1, c_speed = -1;
  auto problem = [&](const std::string& what) {
    ++gt.skipped;
    if (gt.problems.size() < 20) gt.problems.push_back(path.string() + ":" + std::to_string(n) + ": " + what);
  };
  std::map<int64_t, int64_t> numbering;
  while (std::getline(in, line)) {
    ++n;
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    if (header.empty()) {
      header = SplitCsv(line);
      auto find = [&](const std::string& name) {
        for (size_t i = 0; i < header.size(); ++i)
          if (header[i] == name) return static_cast<int>(i);
        return -1;
      };
      c_scan = find("scan_index");
      if (c_scan < 0) throw std::runtime_error(path.string() + ":" + std::to_string(n) + ": header has no scan_index column");
      if (find("x_odom") >= 0 && find("y_odom") >= 0) {
        c_x = find("x_odom");
        c_y = find("y_odom");
        gt.frame = GroundTruthFrame::kGlobal;
      } else if (find("x_laser") >= 0 && find("y_laser") >= 0) {
        c_x = find("x_laser");
        c_y = find("y_laser");
        gt.frame = GroundTruthFrame::kLaser;
      } else {
        throw std::runtime_error(path.string() + ":" + std::to_string(n) +
                                 ": header has neither x_odom,y_odom nor x_laser,y_laser");
      }
      c_speed = find("speed_mps");
      gt.has_speed_column = c_speed >= 0;
      for (size_t i = 0; i < header.size(); ++i) {
        const std::string& h = header[i];
        if (static_cast<int>(i) == c_scan) continue;
        if (h == "id" || EndsWith(h, "_id") || EndsWith(h, "_index")) {
          c_id = static_cast<int>(i);
          gt.id_column = h;
          break;
        }
      }
      continue;
    }
    const auto cells = SplitCsv(line);
    if (cells.size() != header.size()) {
      problem(std::to_string(cells.size()) + " fields, header has " + std::to_string(header.size()));
      continue;
    }
    double s, x, y, id = 0;
    // Scan indices and ids become int64: beyond 2^53 a double holds no exact integer, and
    // beyond 2^63 the conversion is undefined (fuzz finding), so both are bounded.
    constexpr double kMaxIndex = 9007199254740992.0;  // 2^53
    if (!ParseDouble(cells[c_scan], &s) || s < 0 || s != std::floor(s) || s > kMaxIndex) {
      problem("bad scan_index '" + cells[c_scan] + "'");
      continue;
    }
    if (!ParseDouble(cells[c_x], &x) || !ParseDouble(cells[c_y], &y)) {
      problem("bad position '" + cells[c_x] + "," + cells[c_y] + "'");
      continue;
    }
    double speed = std::numeric_limits<double>::quiet_NaN();
    if (c_speed >= 0 && (!ParseDouble(cells[c_speed], &speed) || speed < 0)) {
      problem("bad speed_mps '" + cells[c_speed] + "'");
      continue;
    }
    const auto scan = static_cast<int64_t>(s);
    if (c_id >= 0) {
      if (!ParseDouble(cells[c_id], &id) || !(std::fabs(id) <= kMaxIndex)) {
        problem("bad " + gt.id_column + " '" + cells[c_id] + "'");
        continue;
      }
    } else {
      id = static_cast<double>(numbering[scan]++);
    }
    gt.by_scan[scan].push_back({scan, static_cast<int64_t>(id), Eigen::Vector2d(x, y), speed});
    ++gt.rows;
  }
  if (header.empty()) throw std::runtime_error(path.string() + ": no header row");
  return gt;
}

}  // namespace lookout::datasets
