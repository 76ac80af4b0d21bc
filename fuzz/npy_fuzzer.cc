// .npy float32 arrays (common/npy.h).
#include <exception>

#include "common/npy.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto a = lookout::ReadNpyFloat32(lookout::fuzz::WriteInput(data, size, "array.npy"));
    (void)a;
  } catch (const std::exception&) {
  }
  return 0;
}
