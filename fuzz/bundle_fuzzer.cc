// The deployment bundle (.lkb, `lookout export`): its JSON, format and version checks, the
// embedded model (parsed and validated like a .lkm) and every bundled setting.
#include <exception>
#include <string>

#include "tools/run/bundle.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto b = lookout::run::ParseBundle(lookout::fuzz::AsText(data, size), "fuzz.lkb");
    (void)b;
  } catch (const std::exception&) {
  }
  return 0;
}
