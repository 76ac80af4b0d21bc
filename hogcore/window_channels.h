// WindowColour: the colour cells of detection windows, for the colour verification stage
// (cascade/colour_verifier.h; beyond the paper: Dollar's channel features next to HOG).
// The verifier's descriptor of a window is
//   [ the window's HOG descriptor, read from the grid it was scored on
//     (HogOptions::DescriptorSize() values, hog_grid.h's layout)
//   | per cell (cells in row-major order over the window, the window split into
//     window_width / cell_size x window_height / cell_size equal cells): the CIE L*, u*, v*
//     of the cell's mean colour in the image (cv::COLOR_BGR2Luv of the mean BGR in [0, 1]) ]
// The colour is read from the image the pyramid was built from, over the window's own
// rectangle there, so every level, exact or approximated, sees the same colours; a cell
// reaching outside the image is clipped to it (the edge replicated, as padding does), and
// a cell wholly outside takes the nearest edge pixels. Grey images: u*, v* are about 0.
// Immutable once built; thread-safe.
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "hogcore/hog_grid.h"
#include "hogcore/hog_options.h"

namespace lookout::hog {

inline constexpr int kColourChannels = 3;  // L*, u*, v*

// HOG descriptor size plus kColourChannels values per cell of the window.
int WindowChannelsDescriptorSize(const HogOptions& hog);

class WindowColour {
 public:
  // `image`: CV_8UC3 (BGR) or CV_8UC1, non-empty (throws std::invalid_argument). Builds the
  // image's integral (one pass), so each window then costs a few lookups per cell.
  explicit WindowColour(const cv::Mat& image);

  cv::Size size() const { return size_; }

  // The L*u*v* of each cell of `window` (a rectangle in the image's pixels, positive size;
  // throws std::invalid_argument otherwise) into out[0 .. kColourChannels * cells).
  void Describe(const HogOptions& hog, const cv::Rect2d& window, float* out) const;

 private:
  cv::Size size_;
  cv::Mat sum_;  // CV_32SC3 integral (CV_32SC1 for grey), (rows + 1) x (cols + 1)
  bool grey_ = false;
};

// The verifier's whole descriptor (above) of the window with top-left cell `cell` of `grid`,
// whose rectangle in the image `colour` was built from is `window`, into
// out[0 .. WindowChannelsDescriptorSize(grid.options())): the grid's HOG, then the colours.
void DescribeWindowChannels(const HogGrid& grid, cv::Point cell, const WindowColour& colour,
                            const cv::Rect2d& window, float* out);

}  // namespace lookout::hog
