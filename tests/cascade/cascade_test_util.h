// Random cascades and HOG grids for the cascade tests (seeded).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <random>
#include <vector>

#include "cascade/classical_cascade.h"
#include "hogcore/hog_extractor.h"

namespace lookout::cascade::testing {

// A cascade of `stages` stages of `per_stage` random stumps on default HOG options; the
// thresholds are drawn in the range of normalised HOG values, alphas near the middle of
// each stage's score range so that windows are rejected at various stages.
inline ClassicalCascade RandomCascade(int stages, int per_stage, uint32_t seed) {
  std::mt19937 rng(seed);
  const hog::HogOptions hog;
  std::uniform_int_distribution<int> feat(0, hog.DescriptorSize() - 1);
  std::uniform_real_distribution<float> thr(0.f, 0.25f), v(-1.f, 1.f);
  std::vector<Stage> out;
  for (int k = 0; k < stages; ++k) {
    std::vector<Stump> s;
    float lo = 0, hi = 0;
    for (int j = 0; j < per_stage; ++j) {
      Stump t{feat(rng), thr(rng), v(rng), v(rng)};
      lo += std::min(t.v1, t.v2);
      hi += std::max(t.v1, t.v2);
      s.push_back(t);
    }
    out.emplace_back(std::move(s), lo + 0.3f * (hi - lo));
  }
  return ClassicalCascade(hog, std::move(out));
}

inline cv::Mat RandomImage(int w, int h, uint32_t seed) {
  cv::Mat img(h, w, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
  return img;
}

}  // namespace lookout::cascade::testing
