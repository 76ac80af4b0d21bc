// .lsvm linear-SVM models (the dt-svm peer's weights file).
#include <exception>

#include "cascade/scoring/linear_window_scorer.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto s = lookout::scoring::LinearWindowScorer::Load(
        lookout::fuzz::WriteInput(data, size, "model.lsvm"));
    (void)s;
  } catch (const std::exception&) {
  }
  return 0;
}
