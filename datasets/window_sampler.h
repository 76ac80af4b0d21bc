// Window sampling for training and evaluation (Dalal & Triggs 2005, section 4):
// positive windows from person crops, negative windows from person-free images at every
// position and scale of the pyramid (hogcore/image_pyramid.h), drawn deterministically from a
// seed. Features always come from the dense grid of a pyramid level (SPEC §4), never
// recomputed per window.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "hogcore/image_pyramid.h"
#include "datasets/list_file.h"
#include "hogcore/hog_extractor.h"

namespace lookout::datasets {

// Where the detection window lies in a person crop. The INRIA conventions centre it:
// 96x160 "H96" crops hold the 64x128 window at (16, 16); 70x134 test crops at (3, 3).
// offset.x < 0 means "centred" (computed from the crop and window sizes).
struct CropOptions {
  cv::Point offset{-1, -1};
  bool mirror = false;  // also use the left-right mirror of each crop
  void Validate() const;
};

// The window's top-left pixel in a crop of `crop` size.
cv::Point CropWindowOffset(cv::Size crop, const hog::HogOptions& hog, const CropOptions& o);

// The dense grid of `crop` positioned so that the crop's window lies on the lattice, and
// that window's cell. Throws std::invalid_argument if the window does not fit.
struct CropGrid {
  hog::HogGrid grid;
  int cx = 0, cy = 0;
};
CropGrid ComputeCropGrid(const cv::Mat& crop, const hog::HogExtractor& extractor,
                         const CropOptions& options);

// Samples of one class: rows of DescriptorSize() floats.
struct WindowSamples {
  int dims = 0;
  std::vector<float> data;           // rows * dims
  int64_t rows() const { return dims ? int64_t(data.size()) / dims : 0; }
  const float* row(int64_t i) const { return data.data() + i * dims; }
  int64_t available = 0;             // windows the source could supply
  int images = 0;                    // images read
  std::vector<std::string> skipped;  // "file:line: path: why" for images not read
};

// One descriptor per crop of `crops` (two with mirror). Unreadable crops are skipped and
// listed. Parallel over crops (TBB); the order of rows follows the list.
WindowSamples SamplePositiveWindows(const std::vector<ListEntry>& crops,
                                    const hog::HogExtractor& extractor,
                                    const CropOptions& options,
                                    const ProgressCallback& progress = {});

// The pyramid of the window-level protocol (negative images for sampling and evaluation):
// factors 2 / 1.2^i, INTER_AREA when shrinking, as docs/EVALUATION.md's figures were measured.
inline constexpr hog::PyramidOptions kProtocolPyramid{
    1.2, 2.0, 64, 0, hog::PyramidInterpolation::kAreaWhenShrinking};

struct NegativeSampleOptions {
  hog::PyramidOptions pyramid = kProtocolPyramid;
  int windows_per_image = 10;  // drawn uniformly without replacement among all windows
  bool mirror = false;         // also draw from the mirrored image
  uint64_t seed = 1;
  void Validate() const;
};

// From each image, `windows_per_image` distinct windows drawn uniformly among all
// windows of all its levels, with a generator seeded by (seed, list position): the
// result does not depend on the number of threads. `available` counts every window.
WindowSamples SampleNegativeWindows(const std::vector<ListEntry>& images,
                                    const hog::HogExtractor& extractor,
                                    const NegativeSampleOptions& options,
                                    const ProgressCallback& progress = {});

// Reads an image for HOG: 8-bit, grey or BGR as stored (IMREAD_UNCHANGED, alpha and
// 16 bits converted). Empty Mat if the file is missing or cannot be decoded.
cv::Mat ReadImageForHog(const std::filesystem::path& path);

// The loop of every pass over a list of images: reads entry i's image (ReadImageForHog)
// and calls fn(i, image) in parallel (TBB), `chunk` entries at a time, calling
// on_chunk(entries finished) after each chunk. Returns one error per entry: empty, "missing
// or unreadable image", or what fn threw (the caller then ignores fn's results for it).
// fn must only write to per-entry slots.
std::vector<std::string> ForEachListImage(const std::vector<ListEntry>& entries, size_t chunk,
                                          const std::function<void(size_t, cv::Mat&)>& fn,
                                          const std::function<void(int64_t)>& on_chunk = {});

}  // namespace lookout::datasets
