// Pictures written for people (renders, plots, annotated frames): encoded by OpenCV in the
// format the file name's extension names (.png, .jpg, ...), written atomically.
#pragma once

#include <opencv2/core/mat.hpp>

#include <filesystem>

namespace lookout {

// Throws std::runtime_error naming the file when the image cannot be encoded or written.
void WriteImageAtomically(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace lookout
