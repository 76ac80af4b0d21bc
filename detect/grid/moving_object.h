// One moving object found in one scan (SPEC §3): a cluster of moving cells.
#pragma once

#include <Eigen/Core>

#include <limits>

namespace lookout::grid {

struct MovingObject {
  int id = 0;                  // index within its scan (0, 1, ...), not a track id
  Eigen::Vector2d centroid{0, 0};  // global frame, metres: mean of the cell centres
  Eigen::Vector2d min{0, 0};   // global frame extent (cell-centre bounding box)
  Eigen::Vector2d max{0, 0};
  int cells = 0;               // number of moving cells in the cluster
  // 0: found by Eq. 3 (min_cells moving cells); k > 0: the k-th scan in a row on weaker
  // evidence (continued from hit, non-static cells or kept by the hysteresis gate with
  // continuation on; moving_object_detector.h).
  int coasted = 0;
  // Person-likeness (LaserPipelineOptions::legs): the highest leg-classifier score of the
  // scan's segments on this object (leg_classifier.h; >= the model's decision threshold:
  // leg-like); NaN when no classifier ran or no segment lies on it.
  float person_score = std::numeric_limits<float>::quiet_NaN();
  // Added by the pipeline's leg rule: a leg-like segment near a moving person (the stance
  // leg that Eq. 3 sees as static), not by the detector.
  bool from_legs = false;
};

// Distance from p (global frame) to the object's extent, the box [min, max]; 0 inside.
inline double ExtentDistance(const Eigen::Vector2d& p, const MovingObject& o) {
  return (o.min - p).cwiseMax(p - o.max).cwiseMax(Eigen::Vector2d::Zero()).norm();
}

}  // namespace lookout::grid
