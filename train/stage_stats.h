// StageStats: what training one stage measured; one row of the per-stage table that
// `lookout train` prints and writes as CSV (stages.csv in the output folder).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lookout::train {

struct StageStats {
  int stage = 0;                   // 1-based
  int weak = 0;                    // weak classifiers in the stage
  bool reached_false_alarm = true; // false when the stage stopped at max_weak_per_stage
  int positives = 0;               // the stage's positives (those the earlier stages keep)
  int negatives = 0;               // the stage's negatives (mined), part negatives included
  int part_negatives = 0;          // of those, windows on a part of a person (--part-negatives)
  double hit_rate = 0;             // on the stage's positives
  double false_alarm = 0;          // on the stage's negatives
  double cumulative_hit_rate = 0;  // share of all training positives the cascade keeps
  int64_t windows_scanned = 0;     // negative windows evaluated while mining this stage
  int64_t windows_accepted = 0;    // of those, accepted by the stages before it
  double acceptance_ratio = 0;     // windows_accepted / windows_scanned
  double mining_seconds = 0, boosting_seconds = 0, wall_seconds = 0;

  bool operator==(const StageStats&) const = default;
};

std::string StageStatsCsvHeader();
std::string StageStatsCsvRow(const StageStats& s);
std::string StageStatsCsv(const std::vector<StageStats>& stats);  // header + rows

}  // namespace lookout::train
