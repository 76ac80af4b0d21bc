// The scenario simulator's camera: frames of a datasets::Scenario seen from a pinhole
// camera on the PTU (mount pose in the robot frame, camera_height_m above flat ground,
// horizontal optical axis, pan from the unit), so that the runtime can be run and scored
// without a robot. Walls, the aircraft and boxes are drawn as vertical extrusions of the
// world polygons with a depth per column; pedestrians are composited from real person
// crops (INRIA H96 convention: the person is ~96 px tall in a 96 x 160 crop) scaled to
// their distance, nearest last, hidden behind nearer walls. Without crops no people are
// drawn and frames say so (has_people_truth = false).
//
// The camera is a true pinhole (u = W/2 - f tan(alpha_cam)), whatever column model the
// runtime uses, so the linear model's error can be measured against it.
//
// Thread safety: Grab() is const in effect but reuses buffers: one thread.
#pragma once

#include <opencv2/core.hpp>

#include <filesystem>
#include <numbers>
#include <vector>

#include "datasets/scenario.h"
#include "detect/pointing/sources.h"

namespace lookout::run {

struct SimulatedCameraOptions {
  int width = 572;                     // the paper's 572 x 434 images
  int height = 434;
  double fov_rad = 60 * std::numbers::pi / 180;  // horizontal, 60 deg
  Pose2D mount;                        // PTU in the robot frame
  double camera_height_m = 1.0;
  double person_height_m = 1.75;
  double wall_height_m = 4.0;
  double aircraft_height_m = 3.0;
  double box_height_m = 1.0;

  void Validate() const;  // throws std::invalid_argument naming the field
};

// Reads a crop list (paths relative to the list's folder, as in ../shared/datasets).
// Unreadable images are skipped and counted in *skipped. Throws when the list cannot be
// read or no crop loads.
std::vector<cv::Mat> LoadPersonCrops(const std::filesystem::path& list, int* skipped);

class SimulatedCamera : public pointing::CameraSource {
 public:
  // `crops` may be empty (no people in the frames). The scenario must outlive the camera.
  SimulatedCamera(const SimulatedCameraOptions& options, const datasets::Scenario& scenario,
                  std::vector<cv::Mat> crops);
  bool Grab(double t, const Pose2D& robot, double pan, pointing::CameraFrame* frame) override;

  double focal_px() const { return focal_; }

 private:
  SimulatedCameraOptions options_;
  const datasets::Scenario& scenario_;
  std::vector<cv::Mat> crops_;
  double focal_;
  struct Edge {
    Eigen::Vector2d a, b;
    double height;
    cv::Vec3b colour;
    double length_before;  // along its polygon, for texture
  };
  std::vector<Edge> edges_;
  std::vector<double> depth_;  // per column, along the optical axis
};

}  // namespace lookout::run
