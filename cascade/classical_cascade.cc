#include "cascade/classical_cascade.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lookout::cascade {

ClassicalCascade::ClassicalCascade(hog::HogOptions hog, std::vector<Stage> stages,
                                   Provenance provenance)
    : hog_(hog), stages_(std::move(stages)), provenance_(std::move(provenance)) {
  hog_.Validate();
  const int n = hog_.DescriptorSize();
  for (size_t k = 0; k < stages_.size(); ++k) {
    const Stage& st = stages_[k];
    const std::string where = "ClassicalCascade: stage " + std::to_string(k);
    if (st.stumps().empty()) throw std::invalid_argument(where + " has no stump");
    if (!std::isfinite(st.alpha())) throw std::invalid_argument(where + ": alpha is not finite");
    for (size_t j = 0; j < st.stumps().size(); ++j) {
      const Stump& s = st.stumps()[j];
      if (s.feature < 0 || s.feature >= n)
        throw std::invalid_argument(where + " stump " + std::to_string(j) + ": feature " +
                                    std::to_string(s.feature) + " outside [0, " +
                                    std::to_string(n) + ")");
      if (!std::isfinite(s.threshold) || !std::isfinite(s.v1) || !std::isfinite(s.v2))
        throw std::invalid_argument(where + " stump " + std::to_string(j) +
                                    ": threshold or output is not finite");
    }
    for (size_t j = 0; j < st.splits().size(); ++j) {
      const Split& s = st.splits()[j];
      if (s.feature < 0 || s.feature >= n)
        throw std::invalid_argument(where + " tree " + std::to_string(j) + ": split feature " +
                                    std::to_string(s.feature) + " outside [0, " +
                                    std::to_string(n) + ")");
      if (!std::isfinite(s.threshold))
        throw std::invalid_argument(where + " tree " + std::to_string(j) +
                                    ": split threshold is not finite");
    }
  }
}

size_t ClassicalCascade::num_stumps() const {
  size_t n = 0;
  for (const Stage& s : stages_) n += s.size();
  return n;
}

ClassicalCascade ClassicalCascade::Prefix(size_t n) const {
  if (n > stages_.size()) throw std::invalid_argument("ClassicalCascade::Prefix: too many stages");
  ClassicalCascade c = *this;
  c.stages_.resize(n);
  return c;
}

ClassicalCascade ClassicalCascade::WithStage(Stage stage) const {
  std::vector<Stage> s = stages_;
  s.push_back(std::move(stage));
  return ClassicalCascade(hog_, std::move(s), provenance_);
}

ClassicalCascade ClassicalCascade::WithProvenance(Provenance provenance) const {
  ClassicalCascade c = *this;
  c.provenance_ = std::move(provenance);
  return c;
}

size_t ClassicalCascade::StagesPassed(const float* d) const {
  for (size_t k = 0; k < stages_.size(); ++k)
    if (!stages_[k].Passes(d)) return k;
  return stages_.size();
}

}  // namespace lookout::cascade
