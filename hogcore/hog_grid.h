// HogGrid: the dense HOG of one image. It holds the L2-Hys-normalised histogram of every
// block on the cell lattice (blocks at every cell position), so any window whose corner
// lies on the lattice reads its descriptor, or any single feature, without recomputation.
//
// Layout of a window's descriptor (same as cv::HOGDescriptor): blocks column-major
// (block column outer, block row inner), each block's cells column-major, each cell
// `bins` values. Feature f of a window is therefore
//   Block(wx + bx*s, wy + by*s)[k]   with s = block_stride / cell_size,
//   f = (bx * BlocksPerWindowY() + by) * BlockHistogramSize() + k.
//
// Immutable once computed; safe to read from many threads.
#pragma once

#include <opencv2/core/types.hpp>

#include <cstddef>
#include <vector>

#include "hogcore/cell_geometry.h"
#include "hogcore/hog_options.h"

namespace lookout::hog {

class HogGrid {
 public:
  HogGrid() = default;

  const HogOptions& options() const { return options_; }
  cv::Point origin() const { return origin_; }     // pixel where cell (0,0) starts
  int cells_x() const { return cells_x_; }          // whole cells inside the image
  int cells_y() const { return cells_y_; }
  int blocks_x() const { return blocks_x_; }        // block positions on the lattice
  int blocks_y() const { return blocks_y_; }
  // Window positions (top-left cell) at which a whole window fits.
  int windows_x() const;
  int windows_y() const;

  // The normalised histogram of the block whose top-left cell is (bx, by).
  const float* Block(int bx, int by) const {
    return data_.data() + (static_cast<size_t>(by) * blocks_x_ + bx) * block_size_;
  }

  // Writes the DescriptorSize() values of the window with top-left cell (cx, cy).
  // Requires 0 <= cx < windows_x(), 0 <= cy < windows_y().
  void WindowDescriptor(int cx, int cy, float* out) const;
  std::vector<float> WindowDescriptor(int cx, int cy) const;

  // The rectangle, in source-image pixels, of the window with top-left cell `cell`, for a
  // grid computed on the source resized by `scale` (level pixel = source pixel * scale):
  // corner (origin + cell * cell_size) / scale, size window / scale.
  cv::Rect2d WindowInSource(cv::Point cell, double scale) const;

  // Offsets, in floats from WindowBase(cx, cy), of each of the DescriptorSize()
  // features: feature f of window (cx, cy) is data()[WindowBase(cx, cy) + offsets[f]].
  // Valid for every grid computed with the same options and the same blocks_x().
  std::vector<ptrdiff_t> FeatureOffsets() const;
  size_t WindowBase(int cx, int cy) const {
    return (static_cast<size_t>(cy) * blocks_x_ + cx) * block_size_;
  }
  const float* data() const { return data_.data(); }

  // Memory held, bytes.
  size_t bytes() const { return data_.capacity() * sizeof(float); }

 private:
  friend class HogExtractor;
  HogOptions options_;
  cv::Point origin_{0, 0};
  int cells_x_ = 0, cells_y_ = 0, blocks_x_ = 0, blocks_y_ = 0, block_size_ = 0;
  std::vector<float> data_;
};

}  // namespace lookout::hog
