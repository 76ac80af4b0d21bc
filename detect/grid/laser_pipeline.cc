#include "detect/grid/laser_pipeline.h"

namespace lookout::grid {

void LaserPipelineOptions::Validate() const {
  grid.Validate();
  objects.Validate();
  tracker.Validate();
}

LaserPipeline::LaserPipeline(const LaserPipelineOptions& options)
    : options_(options), grid_(options.grid), detector_(options.objects), tracker_(options.tracker) {}

const MovingDetection& LaserPipeline::Process(const LaserScan& scan) {
  insert_stats_ = grid_.InsertScan(scan);
  detection_ = detector_.Detect(grid_, {scan.laser_pose.x, scan.laser_pose.y});
  if (options_.track) tracker_.Update(scan.timestamp, Centroids());
  return detection_;
}

std::vector<Eigen::Vector2d> LaserPipeline::Centroids() const {
  std::vector<Eigen::Vector2d> c;
  c.reserve(detection_.objects.size());
  for (const auto& o : detection_.objects) c.push_back(o.centroid);
  return c;
}

}  // namespace lookout::grid
