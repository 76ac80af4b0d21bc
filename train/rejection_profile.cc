#include "train/rejection_profile.h"

#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include <cmath>

#include "hogcore/hog_extractor.h"

namespace lookout::train {

hog::PyramidOptions ReportPyramid(double scale_step) {
  hog::PyramidOptions p;
  p.scale_step = scale_step;
  p.first_scale = 1.0;
  p.max_levels = 1 << 20;  // every level that holds a window
  p.interpolation = hog::PyramidInterpolation::kLinear;
  return p;
}

RejectionProfile MeasureRejection(const cascade::CascadeEvaluator& ev,
                                  const std::vector<cv::Mat>& images, double step) {
  const int L = ev.num_stages();
  const hog::HogExtractor extractor(ev.hog());
  std::vector<std::vector<int64_t>> per(images.size(), std::vector<int64_t>(L + 1, 0));
  tbb::parallel_for(size_t(0), images.size(), [&](size_t i) {
    hog::ForEachPyramidLevel(images[i], extractor, ReportPyramid(step), [&](double, const hog::HogGrid& g) {
      for (int cy = 0; cy < g.windows_y(); ++cy)
        for (int cx = 0; cx < g.windows_x(); ++cx) ++per[i][ev.Evaluate(g, cx, cy).stages_passed];
    });
  });
  RejectionProfile r;
  r.rejected_at.assign(L, 0);
  double stages = 0;
  for (const auto& p : per)
    for (int k = 0; k <= L; ++k) {
      r.windows += p[k];
      if (k < L) r.rejected_at[k] += p[k];
      else r.accepted += p[k];
      stages += double(p[k]) * std::min(k + 1, L);
    }
  r.mean_stages = r.windows ? stages / double(r.windows) : 0.0;
  return r;
}

}  // namespace lookout::train
