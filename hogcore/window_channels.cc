#include "hogcore/window_channels.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lookout::hog {

int WindowChannelsDescriptorSize(const HogOptions& hog) {
  const int cells = (hog.window_width / hog.cell_size) * (hog.window_height / hog.cell_size);
  return hog.DescriptorSize() + kColourChannels * cells;
}

namespace {

// OpenCV builds its L*u*v* tables on the first conversion, unguarded: two threads converting
// for the first time at once race on them (and leak one set, which LeakSanitizer reports).
// One conversion behind a function-local static (initialised once, other threads waiting)
// builds them before any detector or trainer thread converts.
void BuildLuvTablesOnce() {
  static const bool built = [] {
    cv::Mat px(1, 1, CV_32FC3, cv::Scalar::all(0.5)), luv;
    cv::cvtColor(px, luv, cv::COLOR_BGR2Luv);
    return true;
  }();
  (void)built;
}

}  // namespace

WindowColour::WindowColour(const cv::Mat& image) {
  BuildLuvTablesOnce();
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("WindowColour: image must be 8-bit, 1 or 3 channels");
  size_ = image.size();
  grey_ = image.channels() == 1;
  // 32-bit sums hold 255 * 8.4 million pixels: photographs up to 4096 x 2048.
  if (double(image.total()) * 255 > 2147483647.0)
    throw std::invalid_argument("WindowColour: image too large for 32-bit sums");
  cv::integral(image, sum_, CV_32S);
}

void WindowColour::Describe(const HogOptions& h, const cv::Rect2d& window, float* out) const {
  if (!(window.width > 0) || !(window.height > 0))
    throw std::invalid_argument("WindowColour::Describe: window of no area");
  const int nx = h.window_width / h.cell_size, ny = h.window_height / h.cell_size;
  const double cw = window.width / nx, ch = window.height / ny;
  // Pixel bounds [lo, hi) of cell k along one axis, clipped to [0, n) and never empty.
  auto bounds = [](double start, double step, int k, int n, int* lo, int* hi) {
    int a = int(std::lround(start + k * step)), b = int(std::lround(start + (k + 1) * step));
    b = std::max(b, a + 1);
    a = std::clamp(a, 0, n - 1);
    b = std::clamp(b, a + 1, n);
    *lo = a;
    *hi = b;
  };
  cv::Mat mean(ny, nx, CV_32FC3), luv;
  for (int cy = 0; cy < ny; ++cy) {
    int y0, y1;
    bounds(window.y, ch, cy, size_.height, &y0, &y1);
    for (int cx = 0; cx < nx; ++cx) {
      int x0, x1;
      bounds(window.x, cw, cx, size_.width, &x0, &x1);
      const float inv = 1.f / (255.f * float((x1 - x0) * (y1 - y0)));
      cv::Vec3f m;
      if (grey_) {
        const int s = sum_.at<int>(y1, x1) - sum_.at<int>(y0, x1) - sum_.at<int>(y1, x0) + sum_.at<int>(y0, x0);
        m = cv::Vec3f::all(float(s) * inv);
      } else {
        const cv::Vec3i s = sum_.at<cv::Vec3i>(y1, x1) - sum_.at<cv::Vec3i>(y0, x1) -
                            sum_.at<cv::Vec3i>(y1, x0) + sum_.at<cv::Vec3i>(y0, x0);
        m = cv::Vec3f(float(s[0]) * inv, float(s[1]) * inv, float(s[2]) * inv);
      }
      mean.at<cv::Vec3f>(cy, cx) = m;
    }
  }
  cv::cvtColor(mean, luv, cv::COLOR_BGR2Luv);
  for (int cy = 0; cy < ny; ++cy)
    for (int cx = 0; cx < nx; ++cx) {
      const cv::Vec3f l = luv.at<cv::Vec3f>(cy, cx);
      *out++ = l[0];
      *out++ = l[1];
      *out++ = l[2];
    }
}

void DescribeWindowChannels(const HogGrid& grid, cv::Point cell, const WindowColour& colour,
                            const cv::Rect2d& window, float* out) {
  grid.WindowDescriptor(cell.x, cell.y, out);
  colour.Describe(grid.options(), window, out + grid.options().DescriptorSize());
}

}  // namespace lookout::hog
