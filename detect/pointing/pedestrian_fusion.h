// Laser-vision fusion (SPEC §5, paper section 3.3.2): the laser target is a pedestrian when
// the visual detector reports a pedestrian whose box centre column Pu lies within Th_u of
// the target's predicted column Tu: |Pu - Tu| < Th_u.
//
// Thread safety: pure functions.
#pragma once

#include <opencv2/core/types.hpp>

#include <vector>

namespace lookout::pointing {

struct FusionResult {
  bool is_pedestrian = false;
  int box_index = -1;         // the detection matched (closest column), -1 when none
  double column_error = 0;    // |Pu - Tu| of that detection
};

// `boxes` are the detector's pedestrian boxes in image pixels; `tu` the predicted column;
// requires th_u > 0. Among the boxes within Th_u, the one nearest in column is returned.
FusionResult FuseTarget(double tu, const std::vector<cv::Rect>& boxes, double th_u);

}  // namespace lookout::pointing
