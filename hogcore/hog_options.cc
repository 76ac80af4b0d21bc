#include "hogcore/hog_options.h"

#include <sstream>
#include <stdexcept>

namespace lookout::hog {
namespace {
[[noreturn]] void Bad(const std::string& field, const std::string& value, const std::string& why) {
  throw std::invalid_argument("HOG option " + field + " = " + value + ": " + why);
}
}  // namespace

void HogOptions::Validate() const {
  if (cell_size < 2 || cell_size > 64) Bad("cell_size", std::to_string(cell_size), "must be 2..64");
  if (bins < 2 || bins > 36) Bad("bins", std::to_string(bins), "must be 2..36");
  if (block_cells < 1 || block_cells > 8)
    Bad("block_cells", std::to_string(block_cells), "must be 1..8");
  if (block_stride < cell_size || block_stride % cell_size != 0)
    Bad("block_stride", std::to_string(block_stride),
        "must be a positive multiple of cell_size (" + std::to_string(cell_size) + ")");
  const int block = BlockSide();
  if (window_width < block || (window_width - block) % block_stride != 0)
    Bad("window_width", std::to_string(window_width),
        "must be block side (" + std::to_string(block) + ") plus a multiple of block_stride");
  if (window_height < block || (window_height - block) % block_stride != 0)
    Bad("window_height", std::to_string(window_height),
        "must be block side (" + std::to_string(block) + ") plus a multiple of block_stride");
  if (!(l2hys_clip > 0.f && l2hys_clip <= 1.f))
    Bad("l2hys_clip", std::to_string(l2hys_clip), "must be in (0, 1]");
}

HogOptions HogOptions::OpenCvCompatible() {
  HogOptions o;
  o.spatial_interpolation = true;
  o.gaussian_block_weight = true;
  return o;
}

std::string HogOptions::ToString() const {
  std::ostringstream s;
  s << "cell=" << cell_size << " bins=" << bins << " block=" << block_cells
    << " stride=" << block_stride << " window=" << window_width << "x" << window_height
    << " spatial=" << spatial_interpolation << " gauss=" << gaussian_block_weight
    << " gamma=" << gamma_correction << " clip=" << l2hys_clip;
  return s.str();
}

}  // namespace lookout::hog
