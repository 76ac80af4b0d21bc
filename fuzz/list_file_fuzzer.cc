// List files of ../shared/datasets (datasets/list_file.h).
#include <exception>

#include "datasets/list_file.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto v = lookout::datasets::ReadListFile(
        lookout::fuzz::WriteInput(data, size, "images.lst"), "/nonexistent-root");
    (void)v;
  } catch (const std::exception&) {
  }
  return 0;
}
