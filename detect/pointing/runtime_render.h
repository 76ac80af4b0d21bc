// The side-by-side view of the paper's Fig. 8-9: the grid view (left) and the camera view
// (right) with the detector's boxes (green: within Th_u of Tu, i.e. the target is a
// pedestrian; yellow: others), the predicted column Tu (red) and Tu +- Th_u (orange), the
// searched region (cyan) and a status line. Pure function; thread-safe.
#pragma once

#include <opencv2/core.hpp>

#include "detect/pointing/robot_runtime.h"

namespace lookout::pointing {

// `grid_view` may be empty (drawn as a grey panel); `camera` may be empty (no frame).
cv::Mat RenderSideBySide(const cv::Mat& grid_view, const cv::Mat& camera,
                         const CycleRecord& record, double th_u_px);

}  // namespace lookout::pointing
