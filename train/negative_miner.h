// NegativeMiner: bootstrapping (SPEC §4): the windows of the negative images that the
// cascade so far accepts become the next stage's negatives.
//
// Sources are (image, mirror, pyramid level) triples; each source's windows are all
// cell-aligned positions of that level. Per stage the sources are visited in an order
// shuffled by (seed, stage), in fixed batches; within a batch sources run in parallel
// (TBB), each into its own result slot, and the slots are appended in order, so the mined
// set depends only on the data, the cascade, the seed and the stage, never on the thread
// count. An accepted window is kept with probability p (per-source seeded generator), p
// chosen from the expected acceptance so that about a quarter of the sources fill the
// request at shallow stages; when a pass with p < 1 ends short, the pass is redone with
// p = 1, so a short result always means the images are exhausted.
//
// Thread safety: Mine is const and may use all threads; do not call it concurrently with
// itself on one object.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <vector>

#include "cascade/classical_cascade.h"
#include "common/progress.h"
#include "train/train_options.h"

namespace lookout::train {

struct MiningResult {
  std::vector<float> descriptors;  // count x descriptor_size, row-major
  int count = 0;
  int64_t windows_scanned = 0;     // windows evaluated by the cascade
  int64_t windows_accepted = 0;    // of those, accepted by every stage so far
  int64_t sources_scanned = 0;
  bool full_pass = false;          // every source was scanned
  double AcceptanceRatio() const {
    return windows_scanned ? double(windows_accepted) / double(windows_scanned) : 0.0;
  }
};

class NegativeMiner {
 public:
  // Keeps a reference to `images` (must outlive the miner).
  NegativeMiner(const std::vector<cv::Mat>& images, const TrainOptions& options);

  int64_t total_windows() const { return total_windows_; }
  size_t num_sources() const { return sources_.size(); }

  // Mines up to `wanted` windows accepted by `cascade` for stage `stage` (0-based).
  // `expected_acceptance` (0, 1]: the share of windows the cascade is expected to accept
  // (product of the stages' false-alarm rates), used only to choose p.
  MiningResult Mine(const cascade::ClassicalCascade& cascade, int stage, int wanted,
                    double expected_acceptance, const ProgressCallback& progress = {}) const;

 private:
  struct Source {
    int image;
    bool mirror;
    double scale;
    cv::Size size;
    int64_t windows;
  };
  MiningResult Pass(const cascade::ClassicalCascade& cascade, int stage, int wanted, double p,
                    const ProgressCallback& progress) const;

  const std::vector<cv::Mat>& images_;
  TrainOptions options_;
  std::vector<Source> sources_;
  int64_t total_windows_ = 0;
};

// SplitMix64: the small, seedable generator used for every random choice of the trainer.
inline uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace lookout::train
