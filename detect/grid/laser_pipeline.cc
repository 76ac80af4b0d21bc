#include "detect/grid/laser_pipeline.h"

namespace lookout::grid {

void LaserPipelineOptions::Validate() const {
  grid.Validate();
  objects.Validate();
  tracker.Validate();
  if (scan_matching) matcher.Validate();
  evidence.Validate();
}

LaserPipeline::LaserPipeline(const LaserPipelineOptions& options)
    : options_(options), grid_(options.grid), detector_(options.objects), tracker_(options.tracker) {
  options_.evidence.Validate();
  if (options_.scan_matching) matcher_.emplace(options_.matcher, options_.grid);
}

const MovingDetection& LaserPipeline::Process(const LaserScan& scan) {
  scan_ = scan;  // reuses the ranges' storage
  if (matcher_) {
    match_ = matcher_->Correct(scan);
    scan_.laser_pose = match_.laser_pose;
    scan_.robot_pose = match_.robot_pose;
  }
  insert_stats_ = grid_.InsertScan(scan_);
  detection_ = detector_.Detect(grid_, {scan_.laser_pose.x, scan_.laser_pose.y});
  const ObjectEvidenceOptions& e = options_.evidence;
  merged_ = MergeFragments(detection_.objects, e.merge_distance_m, e.merge_max_extent_m);
  if (options_.track || e.require_track_motion) tracker_.Update(scan_.timestamp, Centroids());
  held_back_ = e.require_track_motion
                   ? KeepMovingTracks(detection_, tracker_.tracks(), options_.grid.resolution_m, grid_)
                   : 0;
  return detection_;
}

std::vector<Eigen::Vector2d> LaserPipeline::Centroids() const {
  std::vector<Eigen::Vector2d> c;
  c.reserve(detection_.objects.size());
  for (const auto& o : detection_.objects) c.push_back(o.centroid);
  return c;
}

}  // namespace lookout::grid
