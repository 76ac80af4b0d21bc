#include "cascade/scoring/scorer_factory.h"

#include <cstdlib>
#include <stdexcept>
#include <system_error>

#include "cascade/model_file.h"
#include "cascade/scoring/cascade_window_scorer.h"
#include "cascade/scoring/linear_window_scorer.h"

namespace lookout::scoring {

std::vector<std::string> PeerNames() { return {"opencv-default", "dt-svm"}; }

std::unique_ptr<WindowScorer> MakePeerScorer(const std::string& name,
                                             const std::filesystem::path& model_file) {
  if (name == "opencv-default") {
    if (!model_file.empty())
      throw std::invalid_argument("peer opencv-default has built-in weights; it takes no model file");
    return std::make_unique<LinearWindowScorer>(LinearWindowScorer::OpenCvDefaultPeople());
  }
  if (name == "dt-svm") {
    const auto path = model_file.empty() ? FindShippedModel("dt-svm.lsvm") : model_file;
    return std::make_unique<LinearWindowScorer>(LinearWindowScorer::Load(path));
  }
  throw std::invalid_argument("unknown peer '" + name + "' (known: opencv-default, dt-svm)");
}

std::unique_ptr<WindowScorer> MakeModelScorer(const std::filesystem::path& model_file,
                                              cascade::WeightedScore score) {
  const cascade::Model model = cascade::LoadModel(model_file);
  const std::string name = model_file.stem().string();
  if (model.weighted) return std::make_unique<CascadeWindowScorer>(*model.weighted, name, score);
  return std::make_unique<CascadeWindowScorer>(model.classical, name);
}

std::filesystem::path FindShippedModel(const std::string& file_name) {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("LOOKOUT_MODELS"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto d = exe.parent_path();
    dirs.push_back(d / ".." / "models");
    dirs.push_back(d / ".." / ".." / "models");
    dirs.push_back(d / ".." / "share" / "lookout" / "models");
  }
  dirs.emplace_back("models");
  std::string looked;
  for (const auto& d : dirs) {
    const auto p = d / file_name;
    if (std::filesystem::is_regular_file(p, ec)) return p.lexically_normal();
    looked += (looked.empty() ? "" : ", ") + d.lexically_normal().string();
  }
  throw std::runtime_error("model " + file_name + " not found (looked in " + looked +
                           "; set LOOKOUT_MODELS or give the file)");
}

}  // namespace lookout::scoring
