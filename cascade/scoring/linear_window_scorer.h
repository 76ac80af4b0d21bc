// LinearWindowScorer: score = w . x + b over a window's HOG descriptor x (layout of
// hog_grid.h, which is cv::HOGDescriptor's). It serves both linear peers of the
// evaluation: OpenCV's pretrained people detector (OpenCvDefaultPeople) and the
// Dalal-Triggs SVM that train/linear_svm.h learns (stored in models/dt-svm.lsvm).
//
// Model file (text, UTF-8, one item per line; "#" lines are comments):
//   lookout-linear-scorer 1
//   name <word>
//   hog cell=8 bins=9 block=2 stride=8 window=64x128 spatial=0 gauss=0 gamma=1 clip=0.2
//   bias <float>
//   threshold <float>
//   weights <n>
//   <n floats, whitespace separated, any number per line>
// n must equal the descriptor size of the hog line. Load reports file:line on any error.
//
// Immutable after construction; ScoreWindows is const and thread-safe.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cascade/scoring/window_scorer.h"
#include "hogcore/hog_options.h"

namespace lookout::scoring {

class LinearWindowScorer : public WindowScorer {
 public:
  // Requires weights.size() == hog.DescriptorSize() and hog valid (throws
  // std::invalid_argument otherwise).
  LinearWindowScorer(std::string name, std::vector<float> weights, float bias,
                     const hog::HogOptions& hog, float threshold = 0.f);

  std::string Name() const override { return name_; }
  const hog::HogOptions& Hog() const override { return hog_; }
  void ScoreWindows(const hog::HogGrid& grid, std::vector<float>* scores) const override;
  float DecisionThreshold() const override { return threshold_; }

  // w . descriptor + b for one descriptor of Hog().DescriptorSize() values.
  float ScoreDescriptor(const float* descriptor) const;

  const std::vector<float>& weights() const { return weights_; }
  float bias() const { return bias_; }

  // cv::HOGDescriptor::getDefaultPeopleDetector(): 3780 weights in OpenCV's descriptor
  // order and the bias last, applied to grids of hog::HogOptions::OpenCvCompatible().
  // OpenCV trained it on the INRIA training photographs: it has seen our crops.
  static LinearWindowScorer OpenCvDefaultPeople();

  // Writes the model file (format above) atomically; Load reads it back exactly
  // (floats printed with 9 significant digits). Load throws std::runtime_error naming
  // the file and line of the first problem.
  void Save(const std::filesystem::path& path) const;
  static LinearWindowScorer Load(const std::filesystem::path& path);

 private:
  std::string name_;
  std::vector<float> weights_;
  float bias_;
  float threshold_;
  hog::HogOptions hog_;
  // Per block of the window (block-column outer, as in the descriptor): the offset of
  // its top-left cell from the window's top-left cell, in cells.
  std::vector<std::pair<int, int>> block_cells_;
};

// Parses HogOptions::ToString()'s text back; throws std::invalid_argument naming the
// bad key or value. Missing keys keep their defaults.
hog::HogOptions ParseHogOptions(const std::string& text);

}  // namespace lookout::scoring
