// Ground-truth CSVs of the simulator and the labelled logs (datasets/laser_ground_truth.h),
// then their speeds (datasets/truth_speed.h, as `track --gt-min-speed` estimates them) over a
// log of 64 scans, by id and by linking, so fuzzed indices, ids and positions reach both.
#include <exception>
#include <vector>

#include "datasets/laser_ground_truth.h"
#include "datasets/truth_speed.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto gt = lookout::datasets::ReadGroundTruthCsv(
        lookout::fuzz::WriteInput(data, size, "truth.gt.csv"));
    std::vector<double> stamps;
    std::vector<lookout::Pose2D> poses;
    for (int k = 0; k < 64; ++k) stamps.push_back(0.1 * k), poses.push_back({0.05 * k, 0.0, 0.01 * k});
    lookout::datasets::TruthSpeedOptions o;
    o.link_m = 0.5;
    o.group_m = 0.6;
    auto linked = gt;
    lookout::datasets::EstimateTruthSpeeds(&linked, stamps, poses, o);
    if (lookout::datasets::HasPersistentIds(gt)) {
      auto by_id = gt;
      lookout::datasets::EstimateTruthSpeeds(&by_id, stamps, poses, {});
    }
  } catch (const std::exception&) {
  }
  return 0;
}
