#include "detect/pointing/runtime_render.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

namespace lookout::pointing {

cv::Mat RenderSideBySide(const cv::Mat& grid_view, const cv::Mat& camera,
                         const CycleRecord& r, double th_u_px) {
  const int h = camera.empty() ? 434 : camera.rows;
  cv::Mat left;
  if (grid_view.empty()) {
    left = cv::Mat(h, h, CV_8UC3, cv::Scalar(128, 128, 128));
  } else {
    const double s = static_cast<double>(h) / grid_view.rows;
    cv::resize(grid_view, left, cv::Size(), s, s, cv::INTER_AREA);
  }
  cv::Mat right = camera.empty() ? cv::Mat(h, h * 4 / 3, CV_8UC3, cv::Scalar(40, 40, 40))
                                 : camera.clone();
  if (r.target_in_view) {
    const int tu = static_cast<int>(std::lround(r.predicted_column));
    const int lo = static_cast<int>(std::lround(r.predicted_column - th_u_px));
    const int hi = static_cast<int>(std::lround(r.predicted_column + th_u_px));
    cv::line(right, {tu, 0}, {tu, h - 1}, cv::Scalar(0, 0, 255), 2);
    cv::line(right, {lo, 0}, {lo, h - 1}, cv::Scalar(0, 140, 255), 1);
    cv::line(right, {hi, 0}, {hi, h - 1}, cv::Scalar(0, 140, 255), 1);
  }
  if (r.roi.area() > 0 && r.roi.width < right.cols)
    cv::rectangle(right, r.roi, cv::Scalar(255, 255, 0), 1);
  for (const cv::Rect& b : r.boxes) {
    const double pu = b.x + b.width / 2.0;
    const bool match = r.target_in_view && std::abs(pu - r.predicted_column) < th_u_px;
    cv::rectangle(right, b, match ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 220, 220), 2);
  }
  char line[160];
  std::snprintf(line, sizeof line, "t=%.2fs pan=%+.1fdeg target=%d %s%s", r.t,
                r.pan * 180 / 3.14159265358979, r.target_id,
                r.target_in_view ? "in view" : "out of view",
                r.is_pedestrian ? " PEDESTRIAN" : "");
  cv::putText(right, line, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3);
  cv::putText(right, line, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1);
  cv::Mat out;
  cv::hconcat(left, right, out);
  return out;
}

}  // namespace lookout::pointing
