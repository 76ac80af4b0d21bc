#include "train/verifier_trainer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <span>
#include <sstream>
#include <utility>
#include <stdexcept>

#include "cascade/scoring/cascade_window_scorer.h"
#include "datasets/window_sampler.h"
#include "hogcore/image_pyramid.h"
#include "hogcore/window_channels.h"
#include "train/rejection_profile.h"
#include "train/stage_booster.h"

namespace lookout::train {
namespace {

// What one photograph gives: the scores of the windows the cascade accepts over `pyramid`,
// their final scores when `verified` is given, and, with `rows`, their verifier descriptors.
struct Accepted {
  std::vector<float> scores;
  std::vector<float> verified;
  std::vector<float> rows;
};

Accepted AcceptedWindows(const scoring::CascadeWindowScorer& plain,
                         const scoring::CascadeWindowScorer* verified, const cv::Mat& img,
                         const hog::PyramidOptions& pyramid, bool rows) {
  const hog::HogExtractor extractor(plain.Hog());
  const auto& h = plain.Hog();
  const int dims = hog::WindowChannelsDescriptorSize(h);
  const hog::WindowColour colour(img);
  Accepted out;
  std::vector<float> scores;
  hog::ForEachPyramidLevel(img, extractor, pyramid, [&](double s, const hog::HogGrid& g) {
    plain.ScoreWindows(g, &scores);
    for (size_t k = 0; k < scores.size(); ++k) {
      if (!(scores[k] >= plain.DecisionThreshold())) continue;
      const cv::Point cell(int(k % size_t(g.windows_x())), int(k / size_t(g.windows_x())));
      const cv::Rect2d window = g.WindowInSource(cell, s);
      out.scores.push_back(scores[k]);
      if (verified) {
        float score = scores[k];
        verified->Verify(g, std::span(&cell, 1), colour, std::span(&window, 1), std::span(&score, 1));
        out.verified.push_back(score);
      }
      if (rows) {
        const size_t at = out.rows.size();
        out.rows.resize(at + size_t(dims));
        hog::DescribeWindowChannels(g, cell, colour, window, out.rows.data() + at);
      }
    }
  });
  return out;
}

}  // namespace

void VerifierTrainOptions::Validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("VerifierTrainOptions: " + what); };
  if (weak < 1 || weak > 10000) fail("weak = " + std::to_string(weak) + " outside [1, 10000]");
  if (tree_depth != 1 && tree_depth != 2) fail("tree_depth = " + std::to_string(tree_depth) + " is not 1 or 2");
  if (max_negatives < 1) fail("max_negatives = " + std::to_string(max_negatives) + " is below 1");
  if (!(scale_step > 1.0 && scale_step <= 4.0)) fail("scale_step = " + std::to_string(scale_step) + " outside (1, 4]");
  if (operating_every != 0 && operating_every < 2)
    fail("operating_every = " + std::to_string(operating_every) + ": 0 or at least 2");
}

std::string VerifierTrainResult::Summary() const {
  std::ostringstream o;
  o.precision(9);
  o << "colour verification stage: " << (hog_leaves + channel_leaves) << " leaf stumps (" << hog_leaves
    << " on HOG, " << channel_leaves << " on the cells' L*u*v*), learned on "
    << positives << " positives and " << negatives_used << " of the " << negatives_accepted
    << " windows the cascade accepts on " << mining_images << " negative photographs; its false alarm "
    << false_alarm;
  if (has_operating_point)
    o << "; operating point: signed score >= " << operating_min_score << ", reporting " << operating_reported
      << " windows of the " << operating_images << " held-out photographs, as the unverified model did";
  return o.str();
}

VerifierTrainResult TrainVerifier(const cascade::WeightedCascade& model,
                                  const std::vector<cv::Mat>& positives,
                                  const std::vector<cv::Mat>& negatives,
                                  const VerifierTrainOptions& options,
                                  const ProgressCallback& progress) {
  options.Validate();
  if (model.verifier()) throw std::invalid_argument("TrainVerifier: the model already has a verifier");
  if (positives.empty()) throw std::invalid_argument("TrainVerifier: no positive");
  if (negatives.size() < 2) throw std::invalid_argument("TrainVerifier: fewer than two negative photographs");
  const hog::HogOptions& h = model.hog();
  const hog::HogExtractor extractor(h);
  const int dims = hog::WindowChannelsDescriptorSize(h);
  const scoring::CascadeWindowScorer plain(model, "model");
  VerifierTrainResult r;

  // Which photographs mine and which set the operating point.
  const bool op = model.operating_min_score().has_value() && options.operating_every > 0;
  std::vector<int> mine, held;
  for (int i = 0; i < int(negatives.size()); ++i)
    (op && i % options.operating_every == options.operating_every - 1 ? held : mine).push_back(i);
  r.mining_images = int(mine.size());
  r.operating_images = int(held.size());

  hog::PyramidOptions pyramid;
  pyramid.scale_step = options.scale_step;
  pyramid.first_scale = 1.0;
  pyramid.max_levels = 1 << 20;
  pyramid.interpolation = hog::PyramidInterpolation::kAreaWhenShrinking;
  std::vector<Accepted> per(mine.size());
  tbb::parallel_for(size_t(0), mine.size(), [&](size_t k) {
    per[k] = AcceptedWindows(plain, nullptr, negatives[size_t(mine[k])], pyramid, true);
  });
  if (progress) progress({"verifier: mining accepted windows", int64_t(mine.size()), int64_t(mine.size())});
  // Every accepted window as (photograph, index); at most max_negatives of them, drawn.
  std::vector<std::pair<int, int>> found;
  for (size_t k = 0; k < per.size(); ++k)
    for (size_t i = 0; i < per[k].scores.size(); ++i) found.emplace_back(int(k), int(i));
  r.negatives_accepted = int64_t(found.size());
  if (found.empty())
    throw std::runtime_error("TrainVerifier: the cascade accepts no window of the " +
                             std::to_string(mine.size()) + " negative photographs: nothing to learn from");
  if (int64_t(found.size()) > options.max_negatives) {
    std::mt19937_64 rng(options.seed);
    std::shuffle(found.begin(), found.end(), rng);
    found.resize(size_t(options.max_negatives));
    std::sort(found.begin(), found.end());
  }
  r.negatives_used = int(found.size());
  r.positives = int(positives.size());

  // Samples: positives first (StageBooster's layout), then the drawn negatives. A crop is
  // described as the window evaluation scores it: its grid with the window on the lattice.
  std::vector<float> pos_rows(positives.size() * size_t(dims));
  tbb::parallel_for(size_t(0), positives.size(), [&](size_t i) {
    const cv::Mat& crop = positives[i];
    const datasets::CropGrid g = datasets::ComputeCropGrid(crop, extractor, {});
    const cv::Point off = datasets::CropWindowOffset(crop.size(), h, {});
    hog::DescribeWindowChannels(g.grid, {g.cx, g.cy}, hog::WindowColour(crop),
                                cv::Rect2d(off.x, off.y, h.window_width, h.window_height),
                                pos_rows.data() + i * size_t(dims));
  });
  std::vector<const float*> samples;
  for (size_t i = 0; i < positives.size(); ++i) samples.push_back(pos_rows.data() + i * size_t(dims));
  for (const auto& [k, i] : found) samples.push_back(per[size_t(k)].rows.data() + size_t(i) * size_t(dims));
  StageBooster booster(samples, int(positives.size()), dims, 0.99, options.tree_depth);
  for (int k = 0; k < options.weak; ++k) {
    booster.AddWeak();
    if (progress) progress({"verifier: boosting", k + 1, options.weak});
  }
  const cascade::Stage stage = booster.MakeStage();
  r.false_alarm = booster.false_alarm();
  for (const cascade::Stump& s : stage.stumps()) (s.feature < h.DescriptorSize() ? r.hog_leaves : r.channel_leaves)++;
  r.model = model.WithVerifier(cascade::ColourVerifier(h, stage));

  if (op) {
    // As many reports on the held-out photographs as the unverified model made there.
    const scoring::CascadeWindowScorer verified(r.model, "verified");
    std::vector<std::vector<float>> before(held.size()), after(held.size());
    tbb::parallel_for(size_t(0), held.size(), [&](size_t k) {
      const cv::Mat& img = negatives[size_t(held[k])];
      Accepted acc = AcceptedWindows(plain, &verified, img, ReportPyramid(1.25), false);
      before[k] = std::move(acc.scores);
      after[k] = std::move(acc.verified);
    });
    std::vector<float> all;
    int64_t reported = 0;
    for (size_t k = 0; k < held.size(); ++k) {
      for (float s : before[k]) reported += s >= *model.operating_min_score();
      all.insert(all.end(), after[k].begin(), after[k].end());
    }
    const float L = float(model.num_stages());
    float floor = L - 0.5f;
    if (int64_t(all.size()) > reported) {
      std::sort(all.begin(), all.end(), std::greater<float>());
      floor = std::min(L, std::nextafter(all[size_t(reported)], L + 1.f));
    }
    r.model = r.model.WithOperatingMinScore(floor);
    r.has_operating_point = true;
    r.operating_min_score = floor;
    r.operating_reported = std::count_if(all.begin(), all.end(), [&](float s) { return s >= floor; });
  }
  return r;
}

}  // namespace lookout::train
