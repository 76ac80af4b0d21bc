// Command-line flags for hog::HogOptions, shared by every subcommand that computes HOG.
#pragma once

#include "hogcore/hog_options.h"
#include "tools/command.h"

namespace lookout::tools {

// Declares --cell-size, --bins, --block-cells, --block-stride, --window WxH,
// --spatial-interpolation, --gaussian-weight, --no-gamma, --clip and --opencv-compatible.
void AddHogFlags(po::options_description& options);

// Builds the options from parsed flags and validates them (bad values: UsageError).
hog::HogOptions HogOptionsFromFlags(const po::variables_map& vm);

// Parses "WxH" (e.g. 572x434); throws UsageError naming `flag` when it is not.
void ParseSize(const std::string& text, const std::string& flag, int* width, int* height);

}  // namespace lookout::tools
