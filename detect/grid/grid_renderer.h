// Draws the grid like the paper's Fig. 8: unknown (grey), free (white), occupied (black),
// moving cells (red), moving objects (green boxes with their id; magenta, twice as thick,
// when person-like: options.person_min_score), the robot pose (blue, with heading), the
// nearest target (a yellow ring joined to the robot) and the outlines of options.outlines
// (cyan: the self filter's boxes).
// Pure function of its inputs; thread-safe.
#pragma once

#include <opencv2/core.hpp>

#include <limits>
#include <optional>
#include <vector>

#include "detect/grid/moving_object_detector.h"
#include "detect/grid/occupancy_grid.h"
#include "detect/grid/self_filter.h"

namespace lookout::grid {

struct GridRenderOptions {
  Eigen::Vector2d center{0, 0};  // global point at the image centre
  double width_m = 20.0;
  double height_m = 20.0;
  double metres_per_pixel = 0.04;
  // Closed polygons (global frame) drawn in cyan over the rest: the self filter's boxes
  // at the scan's laser pose (LaserBoxOutlines), so that a user sees what is masked.
  std::vector<std::vector<Eigen::Vector2d>> outlines;
  // Objects whose MovingObject::person_score is >= this are drawn person-like (magenta):
  // the leg model's decision threshold when one ran (LegModel::decision_threshold). NaN:
  // every object green, as without a model (a NaN score never passes either).
  float person_min_score = std::numeric_limits<float>::quiet_NaN();

  void Validate() const;  // throws std::invalid_argument naming the field
};

// The corners of each laser-frame box at `laser` (global frame), for options.outlines.
std::vector<std::vector<Eigen::Vector2d>> LaserBoxOutlines(const std::vector<LaserBox>& boxes, const Pose2D& laser);

// Index into detection.objects of the object nearest to `robot` (Euclidean), if any.
std::optional<int> NearestObject(const MovingDetection& detection, const Pose2D& robot);

// A BGR image of the window described by options.
cv::Mat RenderGrid(const OccupancyGrid& grid, const MovingDetection& detection,
                   const Pose2D& robot, const GridRenderOptions& options);

}  // namespace lookout::grid
