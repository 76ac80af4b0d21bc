#include "train/stage_stats.h"

#include <cstdio>

namespace lookout::train {

std::string StageStatsCsvHeader() {
  return "stage,weak,reached_f,positives,negatives,hit_rate,false_alarm,cumulative_hit_rate,"
         "windows_scanned,windows_accepted,acceptance_ratio,mining_s,boosting_s,wall_s,part_negatives";
}

std::string StageStatsCsvRow(const StageStats& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%d,%d,%d,%d,%d,%.6f,%.6f,%.6f,%lld,%lld,%.6g,%.3f,%.3f,%.3f,%d",
                s.stage, s.weak, s.reached_false_alarm ? 1 : 0, s.positives, s.negatives,
                s.hit_rate, s.false_alarm, s.cumulative_hit_rate, (long long)s.windows_scanned,
                (long long)s.windows_accepted, s.acceptance_ratio, s.mining_seconds,
                s.boosting_seconds, s.wall_seconds, s.part_negatives);
  return buf;
}

std::string StageStatsCsv(const std::vector<StageStats>& stats) {
  std::string out = StageStatsCsvHeader() + "\n";
  for (const auto& s : stats) out += StageStatsCsvRow(s) + "\n";
  return out;
}

}  // namespace lookout::train
