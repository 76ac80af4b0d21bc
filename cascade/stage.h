// Stage: one strong classifier of the cascade (SPEC §4, Eq. 5): the score of a window is
// the sum of its stumps' responses, r = sum_j h_j(x), and the window passes the stage
// when r >= alpha. An immutable value; thread-safe.
#pragma once

#include <cstddef>
#include <vector>

#include "cascade/stump.h"

namespace lookout::cascade {

class Stage {
 public:
  Stage() = default;
  // Requires at least one stump (throws std::invalid_argument otherwise).
  Stage(std::vector<Stump> stumps, float alpha);

  const std::vector<Stump>& stumps() const { return stumps_; }
  float alpha() const { return alpha_; }
  size_t size() const { return stumps_.size(); }

  // Score of a descriptor (all features of the window, index = feature).
  float Score(const float* descriptor) const;
  bool Passes(const float* descriptor) const { return Score(descriptor) >= alpha_; }

  // Sum of the stumps' positive-decision values (one stage's share of omega_max, Eq. 7).
  float MaxOmega() const;
  // omega_i of Eq. 8: the sum of the positive-decision values of the stumps that gave the
  // positive decision for this descriptor.
  float Omega(const float* descriptor) const;

  bool operator==(const Stage&) const = default;

 private:
  std::vector<Stump> stumps_;
  float alpha_ = 0.f;
};

}  // namespace lookout::cascade
