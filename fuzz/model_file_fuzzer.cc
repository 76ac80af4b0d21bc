// .lkm models (cascade/model_file.h): header, checksum, JSON payload, stage contents.
#include <exception>

#include "cascade/model_file.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto m = lookout::cascade::ParseModel(lookout::fuzz::AsText(data, size), "fuzz.lkm");
    (void)m;
  } catch (const std::exception&) {
  }
  return 0;
}
