// Laser logs as text: CARMEN (ROBOTLASER1, FLASER, ODOM), CMU (datasets/laser_log_reader.h).
#include <exception>
#include <sstream>
#include <string>

#include "datasets/laser_log_reader.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    std::istringstream in(std::string(lookout::fuzz::AsText(data, size)));
    const auto log = lookout::datasets::ParseLaserLog(in, "fuzz.log");
    (void)log;
  } catch (const std::exception&) {
  }
  return 0;
}
