#include "hogcore/hog_render.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lookout::hog {

void HogRenderOptions::Validate() const {
  if (pixels_per_cell < 4 || pixels_per_cell > 128)
    throw std::invalid_argument("HOG render option pixels_per_cell = " +
                                std::to_string(pixels_per_cell) + ": must be 4..128");
  if (!(gamma > 0.f && gamma <= 4.f))
    throw std::invalid_argument("HOG render option gamma = " + std::to_string(gamma) +
                                ": must be in (0, 4]");
}

cv::Mat RenderCellHistograms(const cv::Mat& cells, int bins, const HogRenderOptions& o) {
  o.Validate();
  if (cells.type() != CV_32F || bins < 1 || cells.cols % bins != 0)
    throw std::invalid_argument("RenderCellHistograms: cells must be CV_32F with cols % bins == 0");
  const int cx_n = cells.cols / bins, cy_n = cells.rows, p = o.pixels_per_cell;
  // Scale by a high percentile, not the maximum: one strong edge would leave the rest dark.
  std::vector<float> values(cells.begin<float>(), cells.end<float>());
  std::nth_element(values.begin(), values.begin() + values.size() * 98 / 100, values.end());
  const double vmax = values[values.size() * 98 / 100];
  cv::Mat out(cy_n * p, cx_n * p, CV_8UC3, cv::Scalar::all(0));
  if (vmax <= 0) return out;
  const double r = p * 0.48;
  for (int cy = 0; cy < cy_n; ++cy) {
    const float* row = cells.ptr<float>(cy);
    for (int cx = 0; cx < cx_n; ++cx) {
      const cv::Point2d c((cx + 0.5) * p, (cy + 0.5) * p);
      for (int b = 0; b < bins; ++b) {
        const double v = std::pow(row[cx * bins + b] / vmax, double(o.gamma));
        if (v < 0.02) continue;
        // Bin b is centred on gradient angle (b + 0.5) * pi / bins (image y down); the
        // edge runs perpendicular to it.
        const double theta = (b + 0.5) * std::numbers::pi / bins + std::numbers::pi / 2;
        const cv::Point2d d(std::cos(theta) * r, std::sin(theta) * r);
        const int g = int(std::lround(255 * std::min(1.0, v)));
        cv::line(out, c - d, c + d, cv::Scalar(g, g, g), 1, cv::LINE_AA);
      }
    }
  }
  return out;
}

}  // namespace lookout::hog
