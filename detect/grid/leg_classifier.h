// The person-likeness (leg) classifier of laser segments: a sum of regression stumps over
// the segment features of leg_features.h (Gentle AdaBoost, trained by train/leg_trainer.h
// with the project's StageBooster), and its model file.
//
// Score(features) = sum over stumps of (x_f <= threshold ? v1 : v2): positive means leg-like
// (Gentle AdaBoost's sign); a segment is leg-like when Score >= decision_threshold.
//
// Model file (text, one field a line, so that an error names its line), format 1:
//   LOOKOUT-LEG-MODEL
//   format 1
//   features 16 points std_dev ... range     (the names of this build's features, in order)
//   jump_distance_m 0.13                     (the segmentation the model was trained on)
//   min_points 3
//   decision_threshold 0
//   data <one line of text>                  (provenance: what it was trained on)
//   options <one line of text>
//   figures <one line of text>
//   stumps N
//   stump <feature> <threshold> <v1> <v2>    (N lines)
//   end
// Floats are written in shortest round-trip form (Load(Save(m)) == m, bit for bit). Loading
// checks every line and throws LegModelError naming the file, the line and the field;
// saving is atomic (WriteFileAtomically). A shipped model is never rewritten: a new
// training run gets a new file name (models/legs_vN.lkleg).
//
// Thread safety: a model is immutable after loading; Score is const.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "detect/grid/leg_features.h"

namespace lookout::grid {

inline constexpr int kLegModelFormatVersion = 1;
inline constexpr std::string_view kLegModelMagic = "LOOKOUT-LEG-MODEL";

class LegModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LegStump {
  int feature = 0;
  float threshold = 0, v1 = 0, v2 = 0;
  bool operator==(const LegStump&) const = default;
};

struct LegModel {
  LegSegmentOptions segments;      // jump distance and min points (max_range_m is not stored)
  std::vector<LegStump> stumps;
  float decision_threshold = 0.f;  // Score >= this: leg-like
  std::string data, options, figures;  // provenance, one line each

  float Score(const LegFeatures& f) const {
    float s = 0.f;
    for (const LegStump& t : stumps) s += f[t.feature] <= t.threshold ? t.v1 : t.v2;
    return s;
  }
  bool LegLike(const LegFeatures& f) const { return Score(f) >= decision_threshold; }
};

std::string SerializeLegModel(const LegModel& model);
// `name` is used in error messages (the file name).
LegModel ParseLegModel(std::string_view text, const std::string& name = "leg model");
void SaveLegModel(const std::filesystem::path& path, const LegModel& model);
LegModel LoadLegModel(const std::filesystem::path& path);

}  // namespace lookout::grid
