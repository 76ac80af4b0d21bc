// A weighted cascade that accepts every window with one score, and a verifier that prefers
// red: for the tests of verification (scorer, detector, trainer).
#pragma once

#include "cascade/colour_verifier.h"
#include "cascade/weighted_cascade.h"
#include "hogcore/window_channels.h"

namespace lookout::cascade::testing {

// One stage, one stump that always gives its positive output: every window is accepted and
// scores L = 1 under the signed score.
inline WeightedCascade AcceptAll() {
  const Stage s({Stump{0, 1e30f, 1.f, -1.f}}, -10.f);
  return WeightedCascade(ClassicalCascade(hog::HogOptions{}, {s}), {0.f});
}

// The u* (red-green) channel of the window's cell (3, 8), near its middle.
inline int MiddleCellU() {
  const hog::HogOptions h;
  return h.DescriptorSize() + hog::kColourChannels * (8 * (h.window_width / h.cell_size) + 3) + 1;
}

// +1 when that cell is red (u* > 20), -1 otherwise.
inline ColourVerifier RedVerifier() {
  return ColourVerifier(hog::HogOptions{}, Stage({Stump{MiddleCellU(), 20.f, -1.f, 1.f}}, 0.f));
}

}  // namespace lookout::cascade::testing
