// ClassicalCascade: the trained boosted cascade of SPEC §4 (3.2.2). A window is a person
// when it passes every stage in order (stage k: r_k >= alpha_k); it is rejected at the
// first stage it fails. The HOG options (window size included) travel with the stages so
// that features are computed at run time exactly as in training.
// An immutable value, produced by the trainer or by LoadModel; thread-safe.
#pragma once

#include <cstddef>
#include <vector>

#include "cascade/provenance.h"
#include "cascade/stage.h"
#include "hogcore/hog_options.h"

namespace lookout::cascade {

class ClassicalCascade {
 public:
  ClassicalCascade() = default;
  // Validates: HOG options valid; every stump's feature in [0, DescriptorSize()); all
  // values finite. Throws std::invalid_argument naming the stage and stump otherwise.
  // Zero stages is allowed (a cascade that accepts every window: the trainer's start).
  ClassicalCascade(hog::HogOptions hog, std::vector<Stage> stages, Provenance provenance = {});

  const hog::HogOptions& hog() const { return hog_; }
  const std::vector<Stage>& stages() const { return stages_; }
  const Provenance& provenance() const { return provenance_; }
  size_t num_stages() const { return stages_.size(); }
  size_t num_stumps() const;

  // The first `n` stages (n <= num_stages()), same HOG options and provenance.
  ClassicalCascade Prefix(size_t n) const;
  // This cascade plus one more stage.
  ClassicalCascade WithStage(Stage stage) const;
  ClassicalCascade WithProvenance(Provenance provenance) const;

  // Number of stages passed by a descriptor (num_stages() when accepted).
  size_t StagesPassed(const float* descriptor) const;
  bool Accepts(const float* descriptor) const { return StagesPassed(descriptor) == num_stages(); }

  // Equal HOG options and stages (provenance is ignored: two runs of the same training
  // differ only in their dates).
  bool SameClassifier(const ClassicalCascade& other) const {
    return hog_ == other.hog_ && stages_ == other.stages_;
  }
  bool operator==(const ClassicalCascade&) const = default;

 private:
  hog::HogOptions hog_;
  std::vector<Stage> stages_;
  Provenance provenance_;
};

}  // namespace lookout::cascade
