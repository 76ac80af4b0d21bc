#include "detect/devices/video_camera.h"

#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace lookout::devices {

VideoCamera::VideoCamera(const std::string& file) : capture_(file) {
  if (!capture_.isOpened()) throw std::runtime_error("camera: cannot open video " + file);
}

VideoCamera::VideoCamera(int index) : capture_(index) {
  if (!capture_.isOpened())
    throw std::runtime_error("camera: cannot open camera index " + std::to_string(index));
}

bool VideoCamera::Read(cv::Mat* image) {
  cv::Mat img;
  if (!capture_.read(img) || img.empty()) return false;
  if (width_ > 0 && height_ > 0 && (img.cols != width_ || img.rows != height_))
    cv::resize(img, img, cv::Size(width_, height_), 0, 0, cv::INTER_AREA);
  *image = img;
  return true;
}

}  // namespace lookout::devices
