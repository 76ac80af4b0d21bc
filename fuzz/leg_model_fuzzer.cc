// .lkleg leg models (detect/grid/leg_classifier.h): header, feature names, options, stumps.
#include <exception>

#include "detect/grid/leg_classifier.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto m = lookout::grid::ParseLegModel(lookout::fuzz::AsText(data, size), "fuzz.lkleg");
    (void)m;
  } catch (const std::exception&) {
  }
  return 0;
}
