#include "hogcore/hog_reference.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lookout::hog {
namespace {

// BORDER_REFLECT_101: -1 -> 1, n -> n-2.
int Reflect(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

// Intensities and their differences are single precision, as the tables of every
// implementation (OpenCV's too) hold them: the choice of colour channel then depends on
// the same float magnitudes here as in the fast path.
float Intensity(const cv::Mat& img, int x, int y, int c, bool gamma) {
  const uchar v = img.ptr<uchar>(Reflect(y, img.rows))[Reflect(x, img.cols) * img.channels() + c];
  return gamma ? std::sqrt(float(v)) : float(v);
}

struct Gradient {
  double magnitude = 0;
  double angle = 0;  // atan2, radians
};

// Centred [-1, 0, 1] derivative; for colour the channel of largest magnitude, channels
// examined in memory order B, G, R and the first of equal ones kept (this is what
// cv::HOGDescriptor's vectorised path does; ties between channels whose gradients point
// differently are common enough in real photographs to matter at 1e-3).
Gradient GradientAt(const cv::Mat& img, int x, int y, bool gamma) {
  Gradient best;
  float best_sq = -1;
  for (int c = 0; c < img.channels(); ++c) {
    const float dx = Intensity(img, x + 1, y, c, gamma) - Intensity(img, x - 1, y, c, gamma);
    const float dy = Intensity(img, x, y + 1, c, gamma) - Intensity(img, x, y - 1, c, gamma);
    const float sq = dx * dx + dy * dy;
    if (sq > best_sq) {
      best_sq = sq;
      best.magnitude = std::sqrt(double(dx) * dx + double(dy) * dy);
      best.angle = std::atan2(double(dy), double(dx));
    }
  }
  return best;
}

}  // namespace

std::vector<float> ReferenceWindowDescriptor(const cv::Mat& image, cv::Point top_left,
                                             const HogOptions& o) {
  o.Validate();
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("ReferenceWindowDescriptor: image must be 8-bit, 1 or 3 channels");
  const int block = o.BlockSide();
  const int nc = o.block_cells;
  const double sigma = block / 4.0;
  std::vector<float> out;
  out.reserve(o.DescriptorSize());
  std::vector<double> hist(o.BlockHistogramSize());
  for (int bx = 0; bx < o.BlocksPerWindowX(); ++bx) {
    for (int by = 0; by < o.BlocksPerWindowY(); ++by) {
      std::fill(hist.begin(), hist.end(), 0.0);
      const int x0 = top_left.x + bx * o.block_stride;
      const int y0 = top_left.y + by * o.block_stride;
      for (int i = 0; i < block; ++i) {      // row within the block
        for (int j = 0; j < block; ++j) {    // column within the block
          const Gradient g = GradientAt(image, x0 + j, y0 + i, o.gamma_correction);
          // Unsigned orientation; bin k is centred at (k + 0.5) * pi / bins.
          double theta = g.angle < 0 ? g.angle + std::numbers::pi : g.angle;
          if (theta >= std::numbers::pi) theta -= std::numbers::pi;
          const double a = theta * o.bins / std::numbers::pi - 0.5;
          const int b0 = int(std::floor(a));
          const double frac = a - b0;
          const int bin0 = (b0 + o.bins) % o.bins;
          const int bin1 = (b0 + 1) % o.bins;
          double w = g.magnitude;
          if (o.gaussian_block_weight) {
            const double di = i - block * 0.5, dj = j - block * 0.5;
            w *= std::exp(-(di * di + dj * dj) / (2 * sigma * sigma));
          }
          // Spatial weights on the cell lattice of the block: triangular around each
          // cell centre, cells outside the block dropped (not renormalised).
          auto vote = [&](int cx, int cy, double ws) {
            if (cx < 0 || cy < 0 || cx >= nc || cy >= nc || ws == 0) return;
            double* h = hist.data() + (cx * nc + cy) * o.bins;
            h[bin0] += w * ws * (1 - frac);
            h[bin1] += w * ws * frac;
          };
          if (o.spatial_interpolation) {
            const double fx = (j + 0.5) / o.cell_size - 0.5, fy = (i + 0.5) / o.cell_size - 0.5;
            const int cx = int(std::floor(fx)), cy = int(std::floor(fy));
            const double tx = fx - cx, ty = fy - cy;
            vote(cx, cy, (1 - tx) * (1 - ty));
            vote(cx + 1, cy, tx * (1 - ty));
            vote(cx, cy + 1, (1 - tx) * ty);
            vote(cx + 1, cy + 1, tx * ty);
          } else {
            vote(j / o.cell_size, i / o.cell_size, 1.0);
          }
        }
      }
      // L2-Hys as cv::HOGDescriptor: v / (|v| + 0.1 n), clip, v / (|v| + 1e-3).
      double sum = 0;
      for (double v : hist) sum += v * v;
      double scale = 1.0 / (std::sqrt(sum) + 0.1 * hist.size());
      sum = 0;
      for (double& v : hist) {
        v = std::min(v * scale, double(o.l2hys_clip));
        sum += v * v;
      }
      scale = 1.0 / (std::sqrt(sum) + 1e-3);
      for (double v : hist) out.push_back(float(v * scale));
    }
  }
  return out;
}

}  // namespace lookout::hog
