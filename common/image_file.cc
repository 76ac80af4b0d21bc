#include "common/image_file.h"

#include <opencv2/imgcodecs.hpp>

#include <stdexcept>
#include <string_view>
#include <vector>

#include "common/atomic_file.h"

namespace lookout {

void WriteImageAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  const std::string ext = path.has_extension() ? path.extension().string() : ".png";
  if (image.empty() || !cv::imencode(ext, image, bytes))
    throw std::runtime_error(path.string() + ": cannot encode the image as " + ext);
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace lookout
