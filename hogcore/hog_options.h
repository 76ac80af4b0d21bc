// HOG configuration (SPEC §4, Dalal & Triggs 2005). One value travels with every model
// so that features are computed at run time exactly as they were in training.
#pragma once

#include <string>

namespace lookout::hog {

struct HogOptions {
  int cell_size = 8;            // pixels per cell side
  int bins = 9;                 // unsigned orientation bins over 0..180 degrees
  int block_cells = 2;          // block side in cells (2 -> 16x16-pixel R-HOG blocks)
  int block_stride = 8;         // pixels between blocks in a window; multiple of cell_size
  int window_width = 64;        // detection window, pixels; (w - block) % stride == 0
  int window_height = 128;
  // Off (default): each pixel votes into its own cell only, so a cell's histogram is the
  // same in every block that holds it and is computed once per image.
  // On: trilinear voting (Dalal-Triggs; OpenCV): a pixel votes into the cells of its block
  // by bilinear weights on the distances to the cell centres, computed per block.
  bool spatial_interpolation = false;
  // Gaussian down-weighting of a block's pixels by their distance to the block centre,
  // sigma = block side / 4 (as cv::HOGDescriptor with winSigma = -1).
  bool gaussian_block_weight = false;
  bool gamma_correction = true;  // square root of intensity (LUT)
  float l2hys_clip = 0.2f;       // L2-Hys clipping threshold

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;

  int BlockSide() const { return block_cells * cell_size; }
  int BlockHistogramSize() const { return bins * block_cells * block_cells; }
  int BlocksPerWindowX() const { return (window_width - BlockSide()) / block_stride + 1; }
  int BlocksPerWindowY() const { return (window_height - BlockSide()) / block_stride + 1; }
  // 3780 for the defaults: 7 x 15 blocks x 36.
  int DescriptorSize() const {
    return BlocksPerWindowX() * BlocksPerWindowY() * BlockHistogramSize();
  }

  // The settings under which descriptors agree with cv::HOGDescriptor(64x128, 16x16,
  // 8x8, 8x8, 9) with its defaults (trilinear voting, Gaussian block weight, L2-Hys 0.2).
  static HogOptions OpenCvCompatible();

  // "cell=8 bins=9 block=2 stride=8 window=64x128 spatial=0 gauss=0 gamma=1 clip=0.2"
  std::string ToString() const;

  bool operator==(const HogOptions&) const = default;
};

}  // namespace lookout::hog
