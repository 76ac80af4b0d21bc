// Computes one descriptor through the installed library; exit 0 when it has 3780 values.
#include <lookout/hogcore/hog_extractor.h>

#include <opencv2/core.hpp>

int main() {
  cv::Mat img(128, 64, CV_8UC1);
  cv::randu(img, 0, 256);
  const lookout::hog::HogExtractor hog;
  return hog.ComputeWindow(img, {0, 0}).size() == 3780 ? 0 : 1;
}
