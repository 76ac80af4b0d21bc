// Ground-truth positions for laser logs, read from CSV files with a header row, as in the
// shared exports (positive_N.gt_legs.csv) and the ones `lookout sim` writes.
//
// Columns (any order; lines starting with '#' are comments): scan_index (0-based index
// of the scan record in its log) and positions: x_odom,y_odom (global/odometry frame)
// preferred when present, else x_laser,y_laser (the laser frame of that scan). The object
// id is the first other column named "id" or ending in "_id" or "_index" (person_id,
// leg_index); without one, rows are numbered per scan. An optional speed_mps column gives
// each label's speed (`lookout sim` writes it; datasets/truth_speed.h estimates it
// otherwise). Malformed rows are counted and
// reported with their line number, never fatal; a missing header column throws
// std::runtime_error naming the file and the column.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace lookout::datasets {

enum class GroundTruthFrame { kGlobal, kLaser };

struct GroundTruthPoint {
  int64_t scan_index = 0;
  int64_t object_id = 0;
  Eigen::Vector2d position{0, 0};  // in `frame`
  // The labelled object's speed over the ground [m/s]: the speed_mps column, or NaN (unknown).
  double speed_mps = std::numeric_limits<double>::quiet_NaN();
};

struct GroundTruth {
  GroundTruthFrame frame = GroundTruthFrame::kGlobal;
  std::string id_column;                       // "" when rows are numbered
  bool has_speed_column = false;               // a speed_mps column was read
  std::map<int64_t, std::vector<GroundTruthPoint>> by_scan;
  int64_t rows = 0;
  int64_t skipped = 0;
  std::vector<std::string> problems;  // first 20, "file:line: reason"
};

GroundTruth ReadGroundTruthCsv(const std::filesystem::path& path);

}  // namespace lookout::datasets
