// A camera source from a video file or a camera index (cv::VideoCapture). The frames do
// not depend on the pan (a real camera on a real PTU moves by itself); no people truth.
// Thread safety: one thread.
#pragma once

#include <opencv2/videoio.hpp>

#include <string>

#include "detect/pointing/robot_runtime.h"

namespace lookout::pointing {

class VideoCamera : public CameraSource {
 public:
  // Throws std::runtime_error naming the file or index when it cannot be opened.
  explicit VideoCamera(const std::string& file);
  explicit VideoCamera(int index);
  // Frames are resized to width x height when both are > 0.
  void set_size(int width, int height) { width_ = width; height_ = height; }
  bool Grab(double t, const Pose2D& robot, double pan, CameraFrame* frame) override;

 private:
  cv::VideoCapture capture_;
  int width_ = 0, height_ = 0;
};

}  // namespace lookout::pointing
