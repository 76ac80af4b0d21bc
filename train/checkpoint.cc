#include "train/checkpoint.h"

#include <cstdint>

#include <nlohmann/json.hpp>

#include <stdexcept>

#include "common/atomic_file.h"

namespace lookout::train {

using nlohmann::json;

void Checkpoint::Save(const std::filesystem::path& dir) const {
  json st = json::array();
  for (const StageStats& s : stats)
    st.push_back({{"stage", s.stage}, {"weak", s.weak}, {"reached_f", s.reached_false_alarm},
                  {"positives", s.positives}, {"negatives", s.negatives},
                  {"hit_rate", s.hit_rate}, {"false_alarm", s.false_alarm},
                  {"cumulative_hit_rate", s.cumulative_hit_rate},
                  {"windows_scanned", s.windows_scanned}, {"windows_accepted", s.windows_accepted},
                  {"acceptance_ratio", s.acceptance_ratio}, {"mining_s", s.mining_seconds},
                  {"boosting_s", s.boosting_seconds}, {"wall_s", s.wall_seconds},
                  {"part_negatives", s.part_negatives}});
  const json j = {{"format", 1},
                  {"options", options},
                  {"options_hash", std::to_string(options_hash)},
                  {"data_hash", std::to_string(data_hash)},
                  {"stages_done", stages_done},
                  {"expected_acceptance", expected_acceptance},
                  {"finished", finished},
                  {"stop_message", stop_message},
                  {"stats", st}};
  WriteFileAtomically(PathIn(dir), j.dump(1) + "\n");
}

Checkpoint Checkpoint::Load(const std::filesystem::path& dir) {
  const auto path = PathIn(dir);
  const std::string text = ReadFile(path);
  Checkpoint c;
  try {
    // Integers must be JSON integers in range: nlohmann's get<int>() of 4.9e61 is an
    // out-of-range float conversion, undefined behaviour (fuzz finding).
    auto integer = [](const json& o, const char* key) -> int64_t {
      const json& v = o.at(key);
      if (!v.is_number_integer())
        throw std::runtime_error(std::string("\"") + key + "\" is not an integer: " + v.dump());
      if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX))
        throw std::runtime_error(std::string("\"") + key + "\" is out of range: " + v.dump());
      return v.get<int64_t>();
    };
    auto small = [&](const json& o, const char* key) -> int {
      const int64_t v = integer(o, key);
      if (v < INT32_MIN || v > INT32_MAX)
        throw std::runtime_error(std::string("\"") + key + "\" is out of range: " + std::to_string(v));
      return static_cast<int>(v);
    };
    const json j = json::parse(text);
    if (small(j, "format") != 1)
      throw std::runtime_error("unknown checkpoint format " + j.at("format").dump());
    c.options = j.at("options").get<std::string>();
    c.options_hash = std::stoull(j.at("options_hash").get<std::string>());
    c.data_hash = std::stoull(j.at("data_hash").get<std::string>());
    c.stages_done = small(j, "stages_done");
    c.expected_acceptance = j.at("expected_acceptance").get<double>();
    c.finished = j.at("finished").get<bool>();
    c.stop_message = j.at("stop_message").get<std::string>();
    for (const json& s : j.at("stats")) {
      StageStats t;
      t.stage = small(s, "stage");
      t.weak = small(s, "weak");
      t.reached_false_alarm = s.at("reached_f");
      t.positives = small(s, "positives");
      t.negatives = small(s, "negatives");
      t.hit_rate = s.at("hit_rate");
      t.false_alarm = s.at("false_alarm");
      t.cumulative_hit_rate = s.at("cumulative_hit_rate");
      t.windows_scanned = integer(s, "windows_scanned");
      t.windows_accepted = integer(s, "windows_accepted");
      t.acceptance_ratio = s.at("acceptance_ratio");
      t.mining_seconds = s.at("mining_s");
      t.boosting_seconds = s.at("boosting_s");
      t.wall_seconds = s.at("wall_s");
      // Absent from the checkpoints of runs before --part-negatives: none.
      t.part_negatives = s.contains("part_negatives") ? small(s, "part_negatives") : 0;
      c.stats.push_back(t);
    }
    if (c.stages_done < 0 || static_cast<size_t>(c.stages_done) != c.stats.size())
      throw std::runtime_error("stages_done does not match the stage table");
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": not a valid checkpoint: " + e.what());
  }
  return c;
}

}  // namespace lookout::train
