#include "cascade/colour_verifier.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hogcore/window_channels.h"

namespace lookout::cascade {

ColourVerifier::ColourVerifier(const hog::HogOptions& hog, Stage stage)
    : hog_(hog), stage_(std::move(stage)) {
  hog_.Validate();
  if (stage_.size() == 0) throw std::invalid_argument("ColourVerifier: empty stage");
  const int n = hog::WindowChannelsDescriptorSize(hog_);
  auto check = [&](int f) {
    if (f < 0 || f >= n)
      throw std::invalid_argument("ColourVerifier: feature " + std::to_string(f) +
                                  " outside the descriptor of " + std::to_string(n) + " values");
  };
  for (const Split& s : stage_.splits()) check(s.feature);
  for (const Stump& s : stage_.stumps()) check(s.feature);
  // Summed in double, then widened by a float ulp each way, so Sum stays inside.
  double lo = 0, hi = 0;
  stage_.ScoreRange(&lo, &hi);
  min_sum_ = std::nextafter(float(lo), -1e30f);
  max_sum_ = std::nextafter(float(hi), 1e30f);
}

int ColourVerifier::descriptor_size() const { return hog::WindowChannelsDescriptorSize(hog_); }

}  // namespace lookout::cascade
