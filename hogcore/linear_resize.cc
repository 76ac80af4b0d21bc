#include "hogcore/linear_resize.h"

#include <opencv2/core.hpp>

#include "hogcore/simd_target.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

// Last: it opens the target regions (and brings <immintrin.h> on x86).
#include "hogcore/simd_pragmas.h"

namespace lookout::hog::detail {

// What the horizontal kernel reads of a LinearResize (its tables, linear_resize.h).
struct ResizeTables {
  int padded_width;
  const int32_t* xofs;
  const int32_t* alpha;
  bool permute_ok;
  const int32_t* group_base;
  const int16_t* group_index;
};

struct ResizeKernels {
  void (*horizontal)(const ResizeTables& t, const uint8_t* row, int16_t* h);
  void (*vertical)(const int16_t* h0, const int16_t* h1, int16_t b0, int16_t b1, int width,
                   int padded_width, int16_t* d);
};

}  // namespace lookout::hog::detail

// The kernels, once per target (linear_resize_kernels.inc; the design is in simd_target.h).
#define LOOKOUT_SIMD_KERNELS "hogcore/linear_resize_kernels.inc"
#define LOOKOUT_SIMD_NAMESPACE lookout::hog
#include "hogcore/simd_copies.inc"

namespace lookout::hog {
namespace {

const detail::ResizeKernels& Kernels() {
  return LOOKOUT_PICK_FOR_ACTIVE_TARGET(kKernels);
}

// OpenCV's INTER_RESIZE_COEF_BITS: coefficients are 11-bit fixed point.
constexpr int kCoefScale = 1 << 11;
// Destination rows are padded to a multiple of this many elements (the widest vector
// step below), so the vector loops need no tail.
constexpr int kPad = 32;
constexpr size_t kRowPadding = 80;

// saturate_cast<short>(float): round to nearest, ties to even (cvRound), then clamp.
int16_t RoundCoef(float v) {
  return int16_t(std::clamp<long>(std::lrint(v), -32768, 32767));
}

}  // namespace

void PlanarImage::Assign(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("PlanarImage: image must be non-empty, 8-bit, 1 or 3 channels");
  image_ = image;
  const int cn = image.channels();
  // Padding after every row: LinearResize's vector loads read up to 64 bytes from a
  // source column (the bytes past the row get weight 0).
  stride_ = size_t(image.cols) + kRowPadding;
  planes_.resize(stride_ * image.rows * cn + kRowPadding);
  if (cn == 1) {
    for (int y = 0; y < image.rows; ++y)
      std::copy_n(image.ptr<uint8_t>(y), image.cols, planes_.data() + y * stride_);
    return;
  }
  cv::Mat planes[3];
  for (int c = 0; c < 3; ++c)
    planes[c] = cv::Mat(image.rows, image.cols, CV_8U, planes_.data() + size_t(c) * image.rows * stride_,
                        stride_);
  cv::split(image, planes);  // the Mats have the right size and type: split writes in place
}

bool LinearResize::SameAsCvResize(cv::Size src, cv::Size dst) {
  return !(src.width == 2 * dst.width && src.height == 2 * dst.height);
}

void LinearResize::Reset(const PlanarImage& src, cv::Size size) {
  if (src.size().empty()) throw std::invalid_argument("LinearResize: empty source image");
  if (size.width < 1 || size.height < 1)
    throw std::invalid_argument("LinearResize: destination size " + std::to_string(size.width) +
                                "x" + std::to_string(size.height) + " must be at least 1x1");
  src_ = &src;
  dst_ = size;
  cn_ = src.channels();
  padded_width_ = (size.width + kPad - 1) / kPad * kPad;
  const int sw = src.size().width, sh = src.size().height;
  // As cv::resize: inv_scale = dst / src in double, scale = 1 / inv_scale, the offset
  // (d + 0.5) * scale - 0.5 rounded to float, its floor the first tap and the rest the
  // weight of the second; at the border the tap is clamped with weight 0 (columns) or
  // the row index clamped (rows).
  const double scale_x = 1.0 / (double(size.width) / sw), scale_y = 1.0 / (double(size.height) / sh);
  xofs_.assign(padded_width_, 0);
  alpha_.assign(padded_width_, 0);
  for (int dx = 0; dx < size.width; ++dx) {
    float fx = float((dx + 0.5) * scale_x - 0.5);
    int sx = int(std::floor(fx));
    fx -= float(sx);
    if (sx < 0) fx = 0.f, sx = 0;
    if (sx >= sw - 1) fx = 0.f, sx = sw - 1;
    const int16_t a0 = RoundCoef((1.f - fx) * kCoefScale), a1 = RoundCoef(fx * kCoefScale);
    xofs_[dx] = sx;
    alpha_[dx] = int32_t(uint32_t(uint16_t(a1)) << 16 | uint16_t(a0));
  }
  // Padding columns repeat the last tap (weight 0), so that a group's taps stay close.
  for (int dx = size.width; dx < padded_width_; ++dx) xofs_[dx] = xofs_[size.width - 1];
  // The taps of 16 consecutive columns lie within 64 source columns for any factor up to
  // about 4 (every pyramid level): then each group reads them with one two-register word
  // permute from 64 source pixels, instead of a (much slower) 16-lane gather.
  const int groups = padded_width_ / 16;
  group_base_.resize(groups);
  group_index_.resize(size_t(groups) * 32);
  permute_ok_ = true;
  for (int g = 0; g < groups; ++g) {
    const int base = xofs_[16 * g];
    group_base_[g] = base;
    for (int i = 0; i < 16; ++i) {
      const int off = xofs_[16 * g + i] - base;
      if (off + 1 > 63) permute_ok_ = false;
      group_index_[size_t(g) * 32 + 2 * i] = int16_t(std::min(off, 62));
      group_index_[size_t(g) * 32 + 2 * i + 1] = int16_t(std::min(off, 62) + 1);
    }
  }
  yofs_.resize(size_t(2) * size.height);
  beta_.resize(size_t(2) * size.height);
  for (int dy = 0; dy < size.height; ++dy) {
    float fy = float((dy + 0.5) * scale_y - 0.5);
    const int sy = int(std::floor(fy));
    fy -= float(sy);
    yofs_[2 * dy] = std::clamp(sy, 0, sh - 1);
    yofs_[2 * dy + 1] = std::clamp(sy + 1, 0, sh - 1);
    beta_[2 * dy] = RoundCoef((1.f - fy) * kCoefScale);
    beta_[2 * dy + 1] = RoundCoef(fy * kCoefScale);
  }
  hrows_.resize(size_t(2) * cn_ * padded_width_);
  hrow_tag_.assign(size_t(2) * cn_, -1);
}

// The horizontal pass of channel c of source row sy, cached (two slots).
const int16_t* LinearResize::HorizontalRow(int sy, int c) {
  const int slot = (sy & 1) * cn_ + c;
  int16_t* h = hrows_.data() + size_t(slot) * padded_width_;
  if (hrow_tag_[slot] == sy) return h;
  hrow_tag_[slot] = sy;
  const detail::ResizeTables t = {padded_width_,     xofs_.data(),       alpha_.data(),
                                  permute_ok_,       group_base_.data(), group_index_.data()};
  Kernels().horizontal(t, src_->Row(c, sy), h);
  return h;
}

void LinearResize::Row(int y, int16_t* const* out) {
  const int r0 = yofs_[2 * y], r1 = yofs_[2 * y + 1];
  const int16_t b0 = beta_[2 * y], b1 = beta_[2 * y + 1];
  for (int c = 0; c < cn_; ++c) {
    const int16_t* h0 = HorizontalRow(r0, c);
    const int16_t* h1 = HorizontalRow(r1, c);
    Kernels().vertical(h0, h1, b0, b1, dst_.width, padded_width_, out[c]);
  }
}

}  // namespace lookout::hog
