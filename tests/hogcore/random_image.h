// Test images for the HOG tests: uniform noise with its left half smoothed (so that the
// gradients are not all noise); with `flat_patches`, also a flat patch and a saturated one
// (zero gradients, clipped values), which the SIMD paths must get right too.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>

namespace lookout::hog::test_images {

inline cv::Mat RandomImage(int w, int h, int type, uint32_t seed, bool flat_patches = false) {
  cv::Mat img(h, w, type);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img(cv::Rect(0, 0, w / 2, h)), img(cv::Rect(0, 0, w / 2, h)), {5, 5}, 1.5);
  if (flat_patches) {
    img(cv::Rect(w / 2, 0, w / 4, h / 3)).setTo(cv::Scalar::all(200));
    img(cv::Rect(w / 2, h / 2, w / 5, h / 4)).setTo(cv::Scalar::all(255));
  }
  return img;
}

}  // namespace lookout::hog::test_images
