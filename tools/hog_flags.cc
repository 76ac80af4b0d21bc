#include "tools/hog_flags.h"

#include <cstdio>

namespace lookout::tools {

void AddHogFlags(po::options_description& options) {
  po::options_description hog("HOG options (defaults: SPEC §4)");
  hog.add_options()
      ("cell-size", po::value<int>()->default_value(8), "cell side, pixels")
      ("bins", po::value<int>()->default_value(9), "unsigned orientation bins")
      ("block-cells", po::value<int>()->default_value(2), "block side, cells")
      ("block-stride", po::value<int>()->default_value(8), "block stride, pixels")
      ("window", po::value<std::string>()->default_value("64x128"), "window WxH, pixels")
      ("spatial-interpolation", po::bool_switch(), "trilinear voting into the block's cells")
      ("gaussian-weight", po::bool_switch(), "Gaussian block weighting (sigma = block/4)")
      ("no-gamma", po::bool_switch(), "no square-root gamma correction")
      ("clip", po::value<float>()->default_value(0.2f), "L2-Hys clipping threshold")
      ("opencv-compatible", po::bool_switch(),
       "cv::HOGDescriptor's settings (trilinear + Gaussian); overrides the two switches");
  options.add(hog);
}

void ParseSize(const std::string& text, const std::string& flag, int* width, int* height) {
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", width, &x, height, &extra) != 3 ||
      (x != 'x' && x != 'X') || *width <= 0 || *height <= 0)
    throw UsageError("--" + flag + " '" + text + "': expected WxH with positive integers");
}

hog::HogOptions HogOptionsFromFlags(const po::variables_map& vm) {
  hog::HogOptions o;
  o.cell_size = vm["cell-size"].as<int>();
  o.bins = vm["bins"].as<int>();
  o.block_cells = vm["block-cells"].as<int>();
  o.block_stride = vm["block-stride"].as<int>();
  ParseSize(vm["window"].as<std::string>(), "window", &o.window_width, &o.window_height);
  o.spatial_interpolation = vm["spatial-interpolation"].as<bool>();
  o.gaussian_block_weight = vm["gaussian-weight"].as<bool>();
  o.gamma_correction = !vm["no-gamma"].as<bool>();
  o.l2hys_clip = vm["clip"].as<float>();
  if (vm["opencv-compatible"].as<bool>()) o.spatial_interpolation = o.gaussian_block_weight = true;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return o;
}

}  // namespace lookout::tools
