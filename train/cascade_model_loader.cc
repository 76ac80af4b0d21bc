#include "train/cascade_model_loader.h"

#include "cascade/model_file.h"
#include "datasets/scorer_factory.h"
#include "train/cascade_window_scorer.h"

namespace lookout::train {

std::unique_ptr<datasets::WindowScorer> LoadCascadeScorer(const std::filesystem::path& file,
                                                           cascade::WeightedScore score) {
  const cascade::Model model = cascade::LoadModel(file);
  const std::string name = file.stem().string();
  if (model.weighted) return std::make_unique<CascadeWindowScorer>(*model.weighted, name, score);
  return std::make_unique<CascadeWindowScorer>(model.classical, name);
}

void RegisterCascadeModelLoader() {
  datasets::SetModelLoader([](const std::filesystem::path& f) { return LoadCascadeScorer(f); });
}

}  // namespace lookout::train
