#include "train/operating_point.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "cascade/cascade_evaluator.h"
#include "hogcore/hog_extractor.h"
#include "hogcore/image_pyramid.h"
#include "train/rejection_profile.h"

namespace lookout::train {

std::string OperatingPoint::Summary() const {
  std::ostringstream o;
  o.precision(9);
  o << "operating point: signed score >= " << min_score << ", reporting " << reported << " of "
    << windows << " calibration negative windows (weighted rule accepts " << weighted_accepted
    << ", classical " << classical_accepted << ")";
  return o.str();
}

OperatingPoint ChooseOperatingPoint(const cascade::ClassicalCascade& classical,
                                    const cascade::WeightedCascade& weighted,
                                    const std::vector<cv::Mat>& images, double step) {
  if (!weighted.classical().SameClassifier(classical))
    throw std::invalid_argument("ChooseOperatingPoint: the weighted cascade is not this cascade's");
  if (images.empty()) throw std::invalid_argument("ChooseOperatingPoint: no image");
  if (!(step > 1.0)) throw std::invalid_argument("ChooseOperatingPoint: scale_step must be > 1");
  const cascade::CascadeEvaluator ec(classical);
  const cascade::CascadeEvaluator ew(weighted, cascade::WeightedScore::kSignedConfidence);
  const hog::HogExtractor extractor(classical.hog());
  std::vector<std::vector<float>> scores(images.size());
  std::vector<int64_t> windows(images.size(), 0), accepted(images.size(), 0);
  tbb::parallel_for(size_t(0), images.size(), [&](size_t i) {
    std::vector<float> sc, sw;
    hog::ForEachPyramidLevel(images[i], extractor, ReportPyramid(step), [&](double, const hog::HogGrid& g) {
      ec.EvaluateAll(g, &sc);
      ew.EvaluateAll(g, &sw);
      windows[i] += static_cast<int64_t>(sc.size());
      for (float s : sc) accepted[i] += s >= ec.DecisionThreshold();
      for (float s : sw)
        if (s >= ew.DecisionThreshold()) scores[i].push_back(s);
    });
  });
  OperatingPoint r;
  std::vector<float> all;
  for (size_t i = 0; i < images.size(); ++i) {
    r.windows += windows[i];
    r.classical_accepted += accepted[i];
    all.insert(all.end(), scores[i].begin(), scores[i].end());
  }
  r.weighted_accepted = static_cast<int64_t>(all.size());
  const float L = static_cast<float>(weighted.num_stages());
  r.min_score = L - 0.5f;
  if (r.weighted_accepted > r.classical_accepted) {
    std::sort(all.begin(), all.end(), std::greater<float>());
    // Strictly above the (N + 1)-th largest: ties there are all left out.
    r.min_score = std::min(L, std::nextafter(all[size_t(r.classical_accepted)], L + 1.f));
  }
  r.reported = std::count_if(all.begin(), all.end(), [&](float s) { return s >= r.min_score; });
  return r;
}

}  // namespace lookout::train
