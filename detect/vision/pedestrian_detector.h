// PedestrianDetector: the one sliding-window detector (SPEC §4, paper 3.2), over any
// scoring::WindowScorer: the cascades, the linear SVM, OpenCV's peer. cv::Mat in,
// detections out; used by `detect`, `eval` (image level), `run`, `demo` and `bench detect`.
//
// The image is scanned over a hog::ImagePyramid; the dense HOG grid of each level is
// computed once and every window (every `stride` pixels) reads its features from it.
// A cascade scorer's windows are evaluated by the cascade's rule with early rejection (a
// level's windows in one CascadeEvaluator::EvaluateMany batch, bit-identical to window by
// window); any other scorer scores the level's grid with ScoreWindows. Windows scoring at
// least the score floor (default: the scorer's DecisionThreshold(), i.e. accepted windows)
// become detections, mapped back to the image and merged by NMS.
//
// Object sizes: min_object_height < window height upsamples the image (small people);
// 0 means "first_scale" (1: no upsampling); max_object_height 0 means "any".
// Border: pad_px > 0 scans the image grown by that many pixels on every side (edges
// replicated), so that windows may cross the border and a person at the edge, whose
// window's margin lies outside the photograph, can be found; boxes are reported in the
// image's co-ordinates, clipped to it.
// Threads: 1 runs on the caller's thread; more runs pyramid levels in parallel with TBB
// (thread-local results merged in level order, so detections never depend on threads).
//
// Verification: a scorer that Verifies() (a model's colour verification stage) re-scores
// each level's accepted windows from the level's grid and the (padded) frame's colours,
// those that can still reach the floor (WindowScorer::MaxVerifiedScore); the floor then
// applies to the final scores.
// Thread safety: Detect is const and may be called from several threads at once (each
// call keeps its own scratch buffers).
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "cascade/scoring/window_scorer.h"
#include "common/detection.h"
#include "detect/vision/non_max_suppression.h"
#include "hogcore/hog_extractor.h"
#include "hogcore/image_pyramid.h"

namespace lookout::vision {

// What box a window reports.
enum class BoxConvention {
  kWindow,          // the window itself (the runtime's, OpenCV's)
  kPersonInWindow,  // INRIA's H96 convention: the person is box_height_fraction of the
                    // window's height, centred, box_aspect (width / height) wide
};

struct DetectorOptions {
  double scale_step = 1.05;    // ratio between pyramid levels, in (1, 4)
  int stride = 8;              // window stride in pixels of a level; multiple of the cell size
  int min_object_height = 0;   // pixels of the input image; 0: first_scale gives the first level
  int max_object_height = 0;   // 0: no limit
  double first_scale = 1.0;    // factor of the first level when min_object_height is 0
  int max_levels = 64;
  int pad_px = 0;              // pixels of replicated border on every side, in [0, 512]
  hog::PyramidInterpolation interpolation = hog::PyramidInterpolation::kLinear;
  // > 0: only every (approximate_levels + 1)-th level's HOG is computed from its pixels, the
  // levels between resample its half cells (hog::PyramidOptions; faster, approximate); in
  // [0, 16]; 0: every level exact (the boxes of the detector before issue 15). Default 3:
  // at the 1.05 step 2.3x faster (AVX2) for a window-level miss rate within 0.004 of the
  // exact path's and a lower Penn-Fudan LAMR (docs/BENCHMARKS.md). A scorer whose HOG
  // cannot be approximated (hog::CanApproximateLevels: OpenCV-compatible voting, as the
  // opencv-default and dt-svm peers') is scanned exactly whatever this says: Pyramid().
  int approximate_levels = 3;
  // Windows scoring below this are not reported; unset: the scorer's DefaultMinScore() (a
  // model's operating point, else its DecisionThreshold()).
  // Evaluation lowers it (the DET curve needs the weak detections too).
  std::optional<float> min_score;
  int max_candidates = 0;      // > 0: only the highest-scoring this many go to NMS
  BoxConvention box = BoxConvention::kWindow;
  double box_height_fraction = 0.75;  // kPersonInWindow only
  double box_aspect = 0.41;           // kPersonInWindow only
  int threads = 1;             // >= 1
  // Beyond the paper: every window is also scored on the frame's left-right mirror (the
  // same window flipped: hog::ImagePyramid::ComputeMirroredLevel), and its score is the
  // mean of the two; it is accepted when both are. The models learn from mirrored pairs, so
  // this averages two looks of one classifier at twice the scan cost. Every level is then
  // scanned exactly (approximate_levels is not used). Off by default.
  bool mirror_average = false;
  // Measure the thread CPU time of each phase into DetectionStats (two clock reads per
  // level and phase; off by default).
  bool measure_phases = false;
  NmsOptions nms;
  // Throws std::invalid_argument naming the field; `hog` gives the window and cell size.
  void Validate(const hog::HogOptions& hog) const;
  // The pyramid these options scan for windows of `hog` (approximate_levels 0 where
  // !hog::CanApproximateLevels(hog)).
  hog::PyramidOptions Pyramid(const hog::HogOptions& hog) const;
};

struct DetectionStats {
  int levels = 0;
  int64_t windows = 0;         // windows evaluated
  int64_t accepted = 0;        // windows at or above the scorer's decision threshold
  std::vector<int64_t> rejected_at;  // cascades: windows rejected at each stage (size: stages)
  // Thread CPU seconds, summed over levels, when DetectorOptions::measure_phases is on:
  // pyramid resizing and HOG of the levels, window evaluation, and NMS.
  double hog_seconds = 0, evaluate_seconds = 0, nms_seconds = 0;
  // Adds another frame's figures (levels are summed too).
  void Add(const DetectionStats& o);
};

class PedestrianDetector {
 public:
  // Validates the options against the scorer's HOG options (throws std::invalid_argument).
  // Requires a non-null scorer, shared (not copied) by copies of the detector.
  PedestrianDetector(std::shared_ptr<const scoring::WindowScorer> scorer, DetectorOptions options);

  const DetectorOptions& options() const { return options_; }
  const scoring::WindowScorer& scorer() const { return *scorer_; }
  // The cascade behind the scorer, or null (scoring::WindowScorer::Cascade).
  const cascade::CascadeEvaluator* cascade() const { return scorer_->Cascade(); }

  // `image`: CV_8UC3 (BGR) or CV_8UC1. Returns detections after NMS, best first.
  std::vector<Detection> Detect(const cv::Mat& image, DetectionStats* stats = nullptr) const;

  // The pyramid factors used for an image of this size (before padding), largest first.
  std::vector<double> Scales(cv::Size image) const;

 private:
  // Detect on the (padded) image itself.
  std::vector<Detection> DetectUnpadded(const cv::Mat& image, DetectionStats* stats) const;

  std::shared_ptr<const scoring::WindowScorer> scorer_;
  DetectorOptions options_;
  hog::PyramidOptions pyramid_;
  float min_score_;
  bool score_floor_ = false;  // compare scores with min_score_ rather than take the decision
  hog::HogExtractor hog_;
};

}  // namespace lookout::vision
