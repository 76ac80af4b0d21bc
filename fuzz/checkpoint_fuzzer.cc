// Training checkpoints (train/checkpoint.h): checkpoint.json as --resume reads it.
#include <exception>

#include "fuzz/fuzz_support.h"
#include "train/checkpoint.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto path = lookout::fuzz::WriteInput(data, size, "checkpoint.json");
    const auto ck = lookout::train::Checkpoint::Load(path.parent_path());
    (void)ck;
  } catch (const std::exception&) {
  }
  return 0;
}
