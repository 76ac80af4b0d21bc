// ImagePyramid: the one scale ladder of the project (SPEC §4: HOG grids are computed once
// per level and every window reads its features from them), used by the detector, the
// window evaluator and sampler, the negative miner, the linear SVM's hard negatives and
// convert's reports.
//
// Level i shows the image resized by factor scales[i] (> 1 is upsampling): the first
// factor is `first_scale`, each next one the previous divided by `scale_step`, while a
// whole window still fits (level size lround(width * s) x lround(height * s)), at most
// `max_levels` levels, and, when max_object_height > 0, while the window does not cover
// more than that many pixels of the original image.
// A window at cell (cx, cy) of level i covers, in the original image,
//   x = cx * cell * (width / level_width), width = window_width * (width / level_width)
// (same for y), i.e. about (cx * cell) / scale and window_width / scale.
//
// Interpolation: kLinear resizes every level bilinearly, and the HOG reads cv::resize's
// INTER_LINEAR values row by row from the image's planes without forming the level
// (HogExtractor::ComputeResized, bit-identical to resizing first); kAreaWhenShrinking uses
// INTER_AREA below scale 1 and INTER_LINEAR above (slower, smoother small levels: what the
// evaluation protocols were measured with). A level of the image's own size is the image.
//
// Approximated levels (approximate_levels = n > 0; Dollar, Appel, Belongie, Perona, "Fast
// Feature Pyramids for Object Detection", PAMI 2014): only every (n+1)-th level, from the
// first, is computed from its pixels; the n levels after it take that level's raw half
// cells (cell_size / 2 pixels a side, summed in the same pass as its cells), each of their
// own cells the area-weighted sum of the half cells its pixels cover (mapped through the
// levels' pixel ratio, clamped at the border), normalised by the area and multiplied by
// the power law (s_exact / s)^kPyramidLambda, then block-normalised as usual. Exact levels
// are bit-identical to n = 0. Needs the default HOG voting (no spatial interpolation or
// Gaussian block weight) and an even cell_size: CanApproximateLevels. The accuracy it costs
// is measured in docs/BENCHMARKS.md (session 11).
//
// Thread safety: ImagePyramid is immutable after construction; ComputeLevel is const and
// may be called from several threads at once (each with its own grid).
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <functional>
#include <vector>

#include "hogcore/hog_extractor.h"
#include "hogcore/hog_grid.h"
#include "hogcore/linear_resize.h"

namespace lookout::hog {

enum class PyramidInterpolation { kLinear, kAreaWhenShrinking };

struct PyramidOptions {
  double scale_step = 1.2;   // ratio between neighbouring levels, in (1, 4]
  double first_scale = 1.0;  // factor of the first (largest) level, in [0.05, 16]
  int max_levels = 64;       // at most this many levels, >= 1
  int max_object_height = 0; // pixels of the original image; 0: no limit
  PyramidInterpolation interpolation = PyramidInterpolation::kLinear;
  int approximate_levels = 0;  // levels resampled after each exact one, in [0, 16]; 0: exact

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

// The size of the level of factor `scale`: lround of each side times the factor.
cv::Size PyramidLevelSize(cv::Size image, double scale);

// The factors for an image of `image` size and the window of `hog`, largest first.
// Empty when the window fits at no level. Requires options.Validate() to pass.
std::vector<double> PyramidScales(cv::Size image, const HogOptions& hog,
                                  const PyramidOptions& options);

// The number of windows of a grid of `level` size (whole cells, blocks on the lattice).
int64_t CountLevelWindows(cv::Size level, const HogOptions& hog);

// The number of windows of all levels (what the levels' grids hold).
int64_t CountPyramidWindows(cv::Size image, const HogOptions& hog, const PyramidOptions& options);

// Whether levels of this HOG can be approximated (PyramidOptions::approximate_levels > 0):
// the default voting (no spatial interpolation, no Gaussian block weight) and an even
// cell_size (approximated levels resample half cells). ImagePyramid refuses the others.
inline bool CanApproximateLevels(const HogOptions& h) {
  return !h.spatial_interpolation && !h.gaussian_block_weight && h.cell_size % 2 == 0;
}

// The power-law exponent of approximated levels (Dollar et al. 2014, gradient histograms
// under downsampling): a cell's votes grow by (s_exact / s)^lambda.
inline constexpr double kPyramidLambda = 0.1;

// A caller's (one thread's) buffers for ComputeLevel: the resized image where one is
// formed, and the cells of the last exact level, which approximated levels resample.
struct PyramidScratch {
  cv::Mat level;
  CellHistogramMap exact, cells;
  CellHistogramMap half;  // the exact level's half cells, which approximated levels resample
  uint64_t pyramid = 0;  // the pyramid (and its level) the exact cells belong to
  int exact_level = -1;
};

class ImagePyramid {
 public:
  // Keeps a reference to `extractor` (must outlive the pyramid) and a shallow copy of
  // `image` (CV_8UC1 or CV_8UC3; empty: no level). Validates `options` and, for kLinear,
  // the image type (throws std::invalid_argument).
  ImagePyramid(const cv::Mat& image, const HogExtractor& extractor, const PyramidOptions& options);

  int levels() const { return int(scales_.size()); }
  const std::vector<double>& scales() const { return scales_; }
  double scale(int level) const { return scales_[size_t(level)]; }
  cv::Size level_size(int level) const { return PyramidLevelSize(image_.size(), scale(level)); }

  // Whether level `level` is computed from its pixels (always, without approximation).
  bool exact(int level) const { return level % (options_.approximate_levels + 1) == 0; }

  // The HOG grid of level `level` (0 <= level < levels()) into `grid` (its storage is
  // reused). `scratch` keeps the exact cells an approximated level needs: going through
  // the levels in order with one scratch computes each exact level once.
  void ComputeLevel(int level, HogGrid* grid, PyramidScratch* scratch) const;
  // The same with a scratch of its own (an approximated level recomputes its exact one).
  void ComputeLevel(int level, HogGrid* grid, cv::Mat* scratch) const;
  // The HOG of the level's left-right mirror (its pixels as ComputeLevel's exact level forms
  // them, flipped), on the mirrored cell lattice: its origin.x is the level's width modulo
  // the cell size, so the mirror's window (windows_x() - 1 - cx, cy) shows the level's
  // window (cx, cy) flipped, and both grids have the same window counts. Exact levels only:
  // requires approximate_levels == 0 (throws std::logic_error). `scratch` as above.
  void ComputeMirroredLevel(int level, HogGrid* grid, cv::Mat* scratch) const;

 private:
  cv::Mat image_;
  const HogExtractor& extractor_;
  PyramidOptions options_;
  std::vector<double> scales_;
  // The raw cells of exact level `level` into scratch->exact.
  void ExactCells(int level, PyramidScratch* scratch) const;
  // The pixels of level `level` (not the image's own size) as cv::resize forms them:
  // INTER_AREA when kAreaWhenShrinking shrinks, else INTER_LINEAR (what the fused kLinear
  // path reads, bit-identical).
  void FormLevel(int level, cv::Mat* out) const;

  PlanarImage planar_;  // kLinear: the image's planes, read by every level
  uint64_t id_ = 0;     // unique per pyramid (PyramidScratch's key)
};

// Calls fn(scale, grid) for each level of `image` that holds a window, largest first, on
// the calling thread (storage reused from level to level).
void ForEachPyramidLevel(const cv::Mat& image, const HogExtractor& extractor,
                         const PyramidOptions& options,
                         const std::function<void(double scale, const HogGrid& grid)>& fn);

}  // namespace lookout::hog
