#include "hogcore/window_channels.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace lookout::hog {

int WindowChannelsMargin(const HogOptions& hog) { return 2 * hog.cell_size; }

int WindowChannelsDescriptorSize(const HogOptions& hog) {
  const int cells = (hog.window_width / hog.cell_size) * (hog.window_height / hog.cell_size);
  return hog.DescriptorSize() + kWindowChannels * cells;
}

void DescribeWindowChannels(const HogExtractor& extractor, const cv::Mat& image,
                            const cv::Rect2d& window, float* out) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("DescribeWindowChannels: image must be 8-bit, 1 or 3 channels");
  if (!(window.width > 0) || !(window.height > 0))
    throw std::invalid_argument("DescribeWindowChannels: window of no area");
  const HogOptions& h = extractor.options();
  const int m = WindowChannelsMargin(h);
  const cv::Size geometry(h.window_width + 2 * m, h.window_height + 2 * m);
  // The context rectangle in the image's pixels, rounded to whole pixels.
  const double sx = window.width / h.window_width, sy = window.height / h.window_height;
  const int x0 = int(std::lround(window.x - m * sx)), y0 = int(std::lround(window.y - m * sy));
  const int w = std::max(1, int(std::lround(geometry.width * sx)));
  const int hh = std::max(1, int(std::lround(geometry.height * sy)));
  // Replicate what lies outside the image (as the detector's padding does).
  const int left = std::max(0, -x0), top = std::max(0, -y0);
  const int right = std::max(0, x0 + w - image.cols), bottom = std::max(0, y0 + hh - image.rows);
  const cv::Rect inside = cv::Rect(x0, y0, w, hh) & cv::Rect(0, 0, image.cols, image.rows);
  cv::Mat cut;
  if (inside.area() == 0) {
    // Wholly outside: the nearest pixel, replicated.
    const int px = std::clamp(x0, 0, image.cols - 1), py = std::clamp(y0, 0, image.rows - 1);
    cv::copyMakeBorder(image(cv::Rect(px, py, 1, 1)), cut, 0, hh - 1, 0, w - 1,
                       cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  } else if (left || top || right || bottom) {
    cv::copyMakeBorder(image(inside), cut, top, bottom, left, right,
                       cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  } else {
    cut = image(inside);
  }
  cv::Mat crop;
  if (cut.size() == geometry) {
    crop = cut;
  } else {
    // Shrinking averages (INTER_AREA, as the evaluation's pyramid); enlarging interpolates.
    const bool shrink = cut.cols > geometry.width || cut.rows > geometry.height;
    cv::resize(cut, crop, geometry, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  if (crop.channels() == 1) cv::cvtColor(crop, crop, cv::COLOR_GRAY2BGR);

  const std::vector<float> hog = extractor.ComputeWindow(crop, {m, m});
  std::copy(hog.begin(), hog.end(), out);
  float* o = out + hog.size();

  const cv::Rect win(m, m, h.window_width, h.window_height);
  cv::Mat unit, luv, grey, gx, gy, mag;
  crop.convertTo(unit, CV_32FC3, 1.0 / 255);
  cv::cvtColor(unit(win), luv, cv::COLOR_BGR2Luv);
  cv::cvtColor(unit, grey, cv::COLOR_BGR2GRAY);
  // Centred [-1, 0, 1] differences (Sobel with ksize 1 is that kernel), halved to the slope.
  cv::Sobel(grey, gx, CV_32F, 1, 0, 1, 0.5, 0, cv::BORDER_REPLICATE);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 1, 0.5, 0, cv::BORDER_REPLICATE);
  cv::magnitude(gx(win), gy(win), mag);
  const int cx_n = h.window_width / h.cell_size, cy_n = h.window_height / h.cell_size;
  const float inv = 1.f / float(h.cell_size * h.cell_size);
  for (int cy = 0; cy < cy_n; ++cy)
    for (int cx = 0; cx < cx_n; ++cx) {
      double s[kWindowChannels] = {0, 0, 0, 0};
      for (int y = cy * h.cell_size; y < (cy + 1) * h.cell_size; ++y) {
        const cv::Vec3f* l = luv.ptr<cv::Vec3f>(y);
        const float* g = mag.ptr<float>(y);
        for (int x = cx * h.cell_size; x < (cx + 1) * h.cell_size; ++x) {
          s[0] += l[x][0];
          s[1] += l[x][1];
          s[2] += l[x][2];
          s[3] += g[x];
        }
      }
      for (int k = 0; k < kWindowChannels; ++k) *o++ = float(s[k]) * inv;
    }
}

}  // namespace lookout::hog
