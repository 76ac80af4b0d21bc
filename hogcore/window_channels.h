// WindowChannels: the descriptor of one detection window read from the image's own pixels,
// for the colour verification stage (cascade/colour_verifier.h; beyond the paper: Dollar's
// channel features next to HOG). A window found on a pyramid level is cut from the source
// image with a context margin, resized to the model's window geometry, and described as
//   [ HOG of the window (HogOptions::DescriptorSize() values, HogExtractor::ComputeWindow,
//     so gradients see the margin's pixels as a crop's do)
//   | per cell (cells in row-major order over the window, cell_size x cell_size pixels):
//     the mean CIE L*, u*, v* (cv::COLOR_BGR2Luv of the colours in [0, 1]) and the mean
//     gradient magnitude (centred differences of the grey image, in [0, 1] units) ]
// so a crop of the training list (the window at (margin, margin), the INRIA H96 layout) and a
// window of a photograph are described alike. Grey images are read as grey colour (u*, v*
// about 0). Pure functions; thread-safe.
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "hogcore/hog_extractor.h"
#include "hogcore/hog_options.h"

namespace lookout::hog {

inline constexpr int kWindowChannels = 4;  // L*, u*, v*, gradient magnitude

// Context around the window, in pixels of the window's geometry on every side (two cells of
// the default HOG: INRIA's 96x160 crops around their 64x128 windows).
int WindowChannelsMargin(const HogOptions& hog);

// HOG descriptor size plus kWindowChannels values per cell of the window.
int WindowChannelsDescriptorSize(const HogOptions& hog);

// Describes `window` (a rectangle of `image` in its pixels, positive size; it may cross the
// border, whose pixels are replicated) into out[0 .. WindowChannelsDescriptorSize(hog)).
// `image`: CV_8UC3 (BGR) or CV_8UC1. `extractor` must use the model's HOG options. Throws
// std::invalid_argument for an empty image, another type or a window of no area.
void DescribeWindowChannels(const HogExtractor& extractor, const cv::Mat& image,
                            const cv::Rect2d& window, float* out);

}  // namespace lookout::hog
