#include "tools/hog_flags.h"

#include <cstdio>
#include <string>

namespace lookout::tools {

void AddHogFlags(po::options_description& options) {
  const hog::HogOptions d;  // the defaults
  const auto state = [](bool on) { return std::string(on ? " (default: on)" : " (default: off)"); };
  po::options_description hog("HOG options (defaults: SPEC §4)");
  hog.add_options()
      ("cell-size", po::value<int>()->default_value(d.cell_size), "cell side [px]")
      ("bins", po::value<int>()->default_value(d.bins), "unsigned orientation bins")
      ("block-cells", po::value<int>()->default_value(d.block_cells), "block side [cells]")
      ("block-stride", po::value<int>()->default_value(d.block_stride), "block stride [px]")
      ("window", po::value<std::string>()->default_value(std::to_string(d.window_width) + "x" +
                                                         std::to_string(d.window_height)),
       "window WxH [px]")
      ("clip", po::value<float>()->default_value(d.l2hys_clip), "L2-Hys clipping threshold");
  AddSwitch(hog, "spatial-interpolation", "trilinear voting into the block's cells" + state(d.spatial_interpolation));
  AddSwitch(hog, "gaussian-weight", "Gaussian block weighting, sigma = block/4" + state(d.gaussian_block_weight));
  AddSwitch(hog, "gamma", "square-root gamma correction" + state(d.gamma_correction));
  AddSwitch(hog, "opencv-compatible",
            "cv::HOGDescriptor's settings (trilinear + Gaussian); overrides the two switches (default: off)");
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
  const auto on = [&vm](const std::string& name, bool fallback) {
    return vm[name].as<bool>() ? true : vm["no-" + name].as<bool>() ? false : fallback;
  };
  o.spatial_interpolation = on("spatial-interpolation", o.spatial_interpolation);
  o.gaussian_block_weight = on("gaussian-weight", o.gaussian_block_weight);
  o.gamma_correction = on("gamma", o.gamma_correction);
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
