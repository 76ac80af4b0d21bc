#include "detect/pointing/pedestrian_fusion.h"

#include <cmath>

namespace lookout::pointing {

FusionResult FuseTarget(double tu, const std::vector<cv::Rect>& boxes, double th_u) {
  FusionResult r;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const double pu = boxes[i].x + boxes[i].width / 2.0;
    const double err = std::abs(pu - tu);
    // Strict inequality as in SPEC §5.
    if (err < th_u && (r.box_index < 0 || err < r.column_error)) {
      r.is_pedestrian = true;
      r.box_index = static_cast<int>(i);
      r.column_error = err;
    }
  }
  return r;
}

}  // namespace lookout::pointing
