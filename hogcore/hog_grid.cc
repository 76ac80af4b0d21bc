#include "hogcore/hog_grid.h"

#include <cstring>

namespace lookout::hog {

int HogGrid::windows_x() const {
  const int s = options_.block_stride / options_.cell_size;
  const int n = blocks_x_ - (options_.BlocksPerWindowX() - 1) * s;
  return n > 0 ? n : 0;
}

int HogGrid::windows_y() const {
  const int s = options_.block_stride / options_.cell_size;
  const int n = blocks_y_ - (options_.BlocksPerWindowY() - 1) * s;
  return n > 0 ? n : 0;
}

void HogGrid::WindowDescriptor(int cx, int cy, float* out) const {
  const int s = options_.block_stride / options_.cell_size;
  const int nbx = options_.BlocksPerWindowX(), nby = options_.BlocksPerWindowY();
  for (int bx = 0; bx < nbx; ++bx)
    for (int by = 0; by < nby; ++by) {
      std::memcpy(out, Block(cx + bx * s, cy + by * s), sizeof(float) * block_size_);
      out += block_size_;
    }
}

std::vector<float> HogGrid::WindowDescriptor(int cx, int cy) const {
  std::vector<float> d(static_cast<size_t>(options_.DescriptorSize()));
  WindowDescriptor(cx, cy, d.data());
  return d;
}

cv::Rect2d HogGrid::WindowInSource(cv::Point cell, double scale) const {
  return {(origin_.x + cell.x * options_.cell_size) / scale, (origin_.y + cell.y * options_.cell_size) / scale,
          options_.window_width / scale, options_.window_height / scale};
}

std::vector<ptrdiff_t> HogGrid::FeatureOffsets() const {
  const int s = options_.block_stride / options_.cell_size;
  std::vector<ptrdiff_t> offsets;
  offsets.reserve(options_.DescriptorSize());
  for (int bx = 0; bx < options_.BlocksPerWindowX(); ++bx)
    for (int by = 0; by < options_.BlocksPerWindowY(); ++by)
      for (int k = 0; k < block_size_; ++k)
        offsets.push_back((static_cast<ptrdiff_t>(by) * s * blocks_x_ + bx * s) * block_size_ + k);
  return offsets;
}

}  // namespace lookout::hog
