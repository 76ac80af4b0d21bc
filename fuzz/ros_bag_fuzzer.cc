// ROS1 bags (datasets/ros_bag_reader.h): records, chunks (none/bz2/lz4), LaserScan messages.
#include <exception>

#include "datasets/ros_bag_reader.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto log = lookout::datasets::ReadRosBagLaserScans(
        lookout::fuzz::WriteInput(data, size, "scans.bag"));
    (void)log;
  } catch (const std::exception&) {
  }
  return 0;
}
