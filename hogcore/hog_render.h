// Pictures of HOG: each cell drawn as a star of line segments, one per orientation bin,
// along the edge direction (perpendicular to the gradient), brightness proportional to
// the bin's share of the strongest cell. For people to look at, not for computation.
#pragma once

#include <opencv2/core/mat.hpp>

namespace lookout::hog {

struct HogRenderOptions {
  int pixels_per_cell = 16;  // output cell size
  float gamma = 0.6f;        // < 1 brightens weak cells so that structure shows
  void Validate() const;     // throws std::invalid_argument naming the field
};

// `cells` as returned by HogExtractor::CellHistograms (rows = cell rows, cols = cells
// times bins, CV_32F). Returns a CV_8UC3 picture of cells.rows * pixels_per_cell rows.
cv::Mat RenderCellHistograms(const cv::Mat& cells, int bins, const HogRenderOptions& options = {});

}  // namespace lookout::hog
