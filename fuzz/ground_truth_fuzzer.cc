// Ground-truth CSVs of the simulator and the labelled logs (datasets/laser_ground_truth.h).
#include <exception>

#include "datasets/laser_ground_truth.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto gt = lookout::datasets::ReadGroundTruthCsv(
        lookout::fuzz::WriteInput(data, size, "truth.gt.csv"));
    (void)gt;
  } catch (const std::exception&) {
  }
  return 0;
}
