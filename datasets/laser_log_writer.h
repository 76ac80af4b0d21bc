// Writes scans as a CARMEN ROBOTLASER1 log in the layout of the shared exports
// (../shared/datasets/laser/.../carmen_export): a no-return reading is written as the
// maximum range, an invalid one as 0.0. Ranges are written to the millimetre (every shared
// log's resolution, and the simulator's: it relies on it). Angles, the maximum range, poses
// and timestamps are written as the shortest text that reads back to the same double, so
// datasets/laser_log_reader.h reads back the very scans of a log with millimetre ranges
// (CMU, BreezySLAM, the CARMEN exports): `sim --log` with no walkers is the log itself.
// Optionally gzip (Boost.Iostreams). The file is written atomically (common/atomic_file.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/laser_scan.h"

namespace lookout::datasets {

// Throws std::runtime_error naming the file when it cannot be written.
void WriteRobotLaser1Log(const std::filesystem::path& path, const std::vector<LaserScan>& scans,
                         bool gzip, const std::string& comment = "");

// One ROBOTLASER1 line (no newline).
std::string FormatRobotLaser1(const LaserScan& scan, const std::string& host = "lookout_sim");

}  // namespace lookout::datasets
