// Window-level evaluation (Dalal & Triggs 2005, section 4): every positive crop's window
// and every window of every pyramid level of the negative images are scored; the DET
// curve is the miss rate against false positives per window (FPPW) as the threshold
// falls. Missing or unreadable images are reported and counted; the rest are evaluated.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/progress.h"
#include "datasets/det_plot.h"
#include "datasets/list_file.h"
#include "datasets/window_sampler.h"
#include "cascade/scoring/window_scorer.h"

namespace lookout::datasets {

struct WindowEvalOptions {
  hog::PyramidOptions pyramid = kProtocolPyramid;  // levels of the negative images
  CropOptions crops;       // where the window lies in a positive crop; mirror adds one
  void Validate() const { pyramid.Validate(); crops.Validate(); }
};

struct WindowEvalResult {
  std::string scorer;
  std::vector<float> positive_scores;   // list order (mirror right after its crop)
  std::vector<float> negative_scores;   // sorted, highest first
  int64_t positives = 0;                // = positive_scores.size()
  int64_t negative_windows = 0;         // = negative_scores.size()
  int positive_images = 0;              // crops read
  int negative_images = 0;              // negative images read
  std::vector<std::string> skipped;     // "path (list line N): why", positives and negatives
  double seconds = 0;                   // wall time, steady clock
};

// Scores everything; parallel over images (TBB, the caller's arena decides threads).
// Progress is reported from the calling thread. Throws only for bad options.
WindowEvalResult EvaluateWindows(const scoring::WindowScorer& scorer,
                                 const std::vector<ListEntry>& positives,
                                 const std::vector<ListEntry>& negatives,
                                 const WindowEvalOptions& options,
                                 const ProgressCallback& progress = {});

// The miss rate at a target FPPW f: the smallest miss rate of any threshold t whose
// false positives #{neg >= t} are at most f * N, i.e. t just above the (floor(fN)+1)-th
// highest negative score; a positive scoring exactly that is missed.
// reachable is false when f * N < 1: no false positive is then allowed and the figure,
// the miss rate with zero false positives, is only an upper bound.
struct FppwPoint {
  double fppw = 0;
  double miss_rate = 1;
  bool reachable = false;
  double threshold = 0;  // the negative score the threshold lies just above
};
FppwPoint MissRateAtFppw(const WindowEvalResult& result, double fppw);

// The DET curve's corners, threshold falling through every positive score:
// (FPPW, miss rate) with FPPW = #{neg >= p} / N and miss = #{pos < p} / P; the first
// point is the threshold above every score (FPPW 0, miss 1). Requires N, P > 0.
std::vector<DetPoint> WindowDetCurve(const WindowEvalResult& result);

}  // namespace lookout::datasets
