// Frames from a video file or a camera index (cv::VideoCapture), optionally resized. The
// frames do not depend on where the camera points (a real camera on a real PTU moves by
// itself); the runtime sees it through a pointing::CameraSource adapter (tools/run).
// Thread safety: one thread.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <string>

namespace lookout::devices {

class VideoCamera {
 public:
  // Throws std::runtime_error naming the file or index when it cannot be opened.
  explicit VideoCamera(const std::string& file);
  explicit VideoCamera(int index);
  // Frames are resized to width x height when both are > 0.
  void set_size(int width, int height) { width_ = width; height_ = height; }
  // The next frame (BGR); false at the end of a video or on a camera error.
  bool Read(cv::Mat* image);

 private:
  cv::VideoCapture capture_;
  int width_ = 0, height_ = 0;
};

}  // namespace lookout::devices
