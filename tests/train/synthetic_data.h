// A small synthetic pedestrian problem the train tests write for themselves: positive
// 64x128 crops with a dark upright body on a noisy background, negative images of noisy
// horizontal texture, and the list files. Seeded, a few milliseconds to write.
#pragma once

#include <filesystem>

#include "train/train_options.h"

namespace lookout::train::testing {

struct SyntheticSet {
  std::filesystem::path pos_list, neg_list;
};

// Writes `positives` crops and `negatives` images (160x160) under `dir`.
SyntheticSet WriteSyntheticSet(const std::filesystem::path& dir, int positives, int negatives,
                               uint32_t seed);

// Options for a fast run on the set: few stages, few weak classifiers, small negatives.
TrainOptions FastOptions(const SyntheticSet& set, const std::filesystem::path& out);

}  // namespace lookout::train::testing
