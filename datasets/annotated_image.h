// AnnotatedImage: one full photograph with its ground truth for image-level evaluation
// (Caltech / Dollar protocol): the people to be found and the regions where detections
// count neither for nor against a detector. Produced by the INRIA reader
// (inria_dataset.h) and the annotation-file reader (annotation_file.h).
#pragma once

#include <opencv2/core/types.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace lookout::datasets {

struct AnnotatedImage {
  std::filesystem::path path;       // the image file (may be missing: evaluation counts it)
  std::vector<cv::Rect2d> boxes;    // people, pixels, x/y = top-left corner
  std::vector<cv::Rect2d> ignore;   // ignore regions, pixels
  std::string source;               // where it was declared, "file:line", for messages
};

}  // namespace lookout::datasets
