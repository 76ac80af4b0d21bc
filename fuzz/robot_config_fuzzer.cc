// The runtime's YAML configuration (robot.yml): every key, type and range check.
#include <exception>
#include <string>

#include "tools/run/robot_config.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto c = lookout::run::ParseRobotConfig(
        std::string(lookout::fuzz::AsText(data, size)), "fuzz.yml");
    (void)c;
  } catch (const std::exception&) {
  }
  return 0;
}
