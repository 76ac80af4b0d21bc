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
  const size_t step = stage_.trees() ? 2 : 1;
  const auto& st = stage_.stumps();
  for (size_t j = 0; j < st.size(); j += step) {
    float l = std::min(st[j].v1, st[j].v2), h = std::max(st[j].v1, st[j].v2);
    if (step == 2) {
      l = std::min({l, st[j + 1].v1, st[j + 1].v2});
      h = std::max({h, st[j + 1].v1, st[j + 1].v2});
    }
    lo += l;
    hi += h;
  }
  min_sum_ = std::nextafter(float(lo), -1e30f);
  max_sum_ = std::nextafter(float(hi), 1e30f);
}

int ColourVerifier::descriptor_size() const { return hog::WindowChannelsDescriptorSize(hog_); }

}  // namespace lookout::cascade
