// What the runtime loop (robot_runtime.h) reads its inputs through, so that each side can
// be the simulator, a log, a live sensor, a camera or a fake in tests:
//  - LaserSource: one LaserFrame per scan (time, robot pose, moving-object centroids in
//    the global frame with their person-likeness when a leg classifier ran, and ground
//    truth when known);
//  - CameraSource: a frame for a time, robot pose and pan (with the people it shows when
//    known, for scoring);
//  - FrameDetector: pedestrian boxes (and their windows) in an image (tools/run wraps
//    vision::PedestrianDetector).
// The PTU is a devices::PanUnit (detect/devices/pan_unit.h). Implementations live with what
// they wrap: the grid laser source and the cameras in tools/run/, fakes in tests.
//
// Thread safety: a source is used from the runtime's thread only.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <functional>
#include <optional>
#include <vector>

#include "common/pose2d.h"

namespace lookout::pointing {

struct TruthPerson {
  int id = 0;
  Eigen::Vector2d position{0, 0};  // global frame
};

struct LaserFrame {
  double t = 0;                             // seconds
  Pose2D robot;                             // global frame
  std::vector<Eigen::Vector2d> objects;     // moving-object centroids, global frame
  // Person-likeness of each object, same order as `objects` (grid::MovingObject::
  // person_score: the leg classifier's best segment on it, >= the model's decision
  // threshold = leg-like; NaN: no segment on it). Empty: no classifier ran (every object
  // unscored). Any other size is an error (RobotRuntime::Run throws).
  std::vector<float> person_scores;
  bool has_truth = false;
  std::vector<TruthPerson> truth;           // people the laser sees (simulation)
};

class LaserSource {
 public:
  virtual ~LaserSource() = default;
  // The next scan's frame; false at the end.
  virtual bool Next(LaserFrame* frame) = 0;
  // A top view of the latest state for renders (BGR), marking `target` when given; may be
  // empty when the source cannot draw.
  virtual cv::Mat RenderView(const Pose2D& robot, const std::optional<Eigen::Vector2d>& target) {
    return {};
  }
};

struct VisiblePerson {
  int id = 0;
  cv::Rect box;             // the person's extent in the image (clipped)
  bool unoccluded = false;  // fully in the image and not hidden by a wall or a nearer person
};

struct CameraFrame {
  cv::Mat image;                    // BGR
  bool has_people_truth = false;    // people were rendered and `people` lists them
  std::vector<VisiblePerson> people;
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  // The frame at time t with the robot at `robot` and the camera at pan `pan` (mount
  // frame). False when no frame is available (end of a video, camera error).
  virtual bool Grab(double t, const Pose2D& robot, double pan, CameraFrame* frame) = 0;
};

// One detection of a FrameDetector: the reported (person) box and the detector window it
// came from (docs/DETECTION.md's box convention), both in the image's pixels.
struct FrameBox {
  cv::Rect box;
  cv::Rect window;
};

using FrameDetector = std::function<std::vector<FrameBox>(const cv::Mat& image)>;

}  // namespace lookout::pointing
