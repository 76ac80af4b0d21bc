#include "detect/grid/grid_renderer.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lookout::grid {

void GridRenderOptions::Validate() const {
  auto bad = [](const char* f, double v) {
    throw std::invalid_argument(std::string("GridRenderOptions.") + f + " = " +
                                std::to_string(v) + ": must be > 0");
  };
  if (!(width_m > 0)) bad("width_m", width_m);
  if (!(height_m > 0)) bad("height_m", height_m);
  if (!(metres_per_pixel > 0)) bad("metres_per_pixel", metres_per_pixel);
  if (width_m / metres_per_pixel > 8000 || height_m / metres_per_pixel > 8000)
    throw std::invalid_argument("GridRenderOptions: image larger than 8000 pixels a side");
}

std::optional<int> NearestObject(const MovingDetection& detection, const Pose2D& robot) {
  std::optional<int> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < detection.objects.size(); ++i) {
    const double d = (detection.objects[i].centroid - Eigen::Vector2d(robot.x, robot.y)).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

cv::Mat RenderGrid(const OccupancyGrid& grid, const MovingDetection& detection,
                   const Pose2D& robot, const GridRenderOptions& options) {
  options.Validate();
  const int w = static_cast<int>(std::lround(options.width_m / options.metres_per_pixel));
  const int h = static_cast<int>(std::lround(options.height_m / options.metres_per_pixel));
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(160, 160, 160));
  const double res = grid.options().resolution_m;
  const double x0 = options.center.x() - options.width_m / 2;
  const double y1 = options.center.y() + options.height_m / 2;
  const int step = std::max(1, static_cast<int>(std::lround(options.metres_per_pixel / res)));
  // Image rows grow downwards, global y upwards.
  auto to_px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>((p.x() - x0) / options.metres_per_pixel),
                     static_cast<int>((y1 - p.y()) / options.metres_per_pixel));
  };
  for (int r = 0; r < h; ++r) {
    auto* row = img.ptr<cv::Vec3b>(r);
    for (int c = 0; c < w; ++c) {
      const CellIndex base = grid.WorldToCell(
          {x0 + c * options.metres_per_pixel, y1 - (r + 1) * options.metres_per_pixel});
      int occupied = 0, free = 0;
      for (int dy = 0; dy < step; ++dy)
        for (int dx = 0; dx < step; ++dx) {
          const int l = grid.QuantizedLogOdds({base.x + dx, base.y + dy});
          occupied += l > 0;
          free += l < 0;
        }
      if (occupied) row[c] = cv::Vec3b(0, 0, 0);
      else if (free) row[c] = cv::Vec3b(255, 255, 255);
    }
  }
  const int dot = std::max(1, static_cast<int>(std::lround(0.03 / options.metres_per_pixel)));
  for (const CellIndex& m : detection.moving_cells)
    cv::circle(img, to_px(grid.CellCenter(m)), dot, cv::Scalar(0, 0, 255), cv::FILLED);
  for (const MovingObject& o : detection.objects) {
    const cv::Point a = to_px(o.min - Eigen::Vector2d(0.1, 0.1));
    const cv::Point b = to_px(o.max + Eigen::Vector2d(0.1, 0.1));
    // NaN on either side compares false: unscored objects and no threshold stay green.
    const bool person = o.person_score >= options.person_min_score;
    cv::rectangle(img, a, b, person ? cv::Scalar(255, 0, 255) : cv::Scalar(0, 170, 0), person ? 2 : 1);
    cv::putText(img, std::to_string(o.id), cv::Point(b.x + 2, b.y), cv::FONT_HERSHEY_SIMPLEX,
                0.35, person ? cv::Scalar(160, 0, 160) : cv::Scalar(0, 120, 0), 1);
  }
  const Eigen::Vector2d rp(robot.x, robot.y);
  if (const auto n = NearestObject(detection, robot)) {
    const auto& o = detection.objects[*n];
    cv::line(img, to_px(rp), to_px(o.centroid), cv::Scalar(0, 200, 255), 1);
    cv::circle(img, to_px(o.centroid), std::max(4, static_cast<int>(0.4 / options.metres_per_pixel)),
               cv::Scalar(0, 200, 255), 2);
  }
  const int rr = std::max(3, static_cast<int>(std::lround(0.3 / options.metres_per_pixel)));
  cv::circle(img, to_px(rp), rr, cv::Scalar(255, 80, 0), cv::FILLED);
  const Eigen::Vector2d head = rp + 0.6 * Eigen::Vector2d(std::cos(robot.theta), std::sin(robot.theta));
  cv::line(img, to_px(rp), to_px(head), cv::Scalar(255, 80, 0), 2);
  for (const auto& polygon : options.outlines) {
    std::vector<cv::Point> px;
    for (const Eigen::Vector2d& p : polygon) px.push_back(to_px(p));
    cv::polylines(img, px, true, cv::Scalar(255, 255, 0), 1);
  }
  return img;
}

std::vector<std::vector<Eigen::Vector2d>> LaserBoxOutlines(const std::vector<LaserBox>& boxes, const Pose2D& laser) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (const LaserBox& b : boxes)
    out.push_back({laser.ToParent({b.x_min, b.y_min}), laser.ToParent({b.x_max, b.y_min}),
                   laser.ToParent({b.x_max, b.y_max}), laser.ToParent({b.x_min, b.y_max})});
  return out;
}

}  // namespace lookout::grid
