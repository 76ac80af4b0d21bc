// Readers for the original INRIA Person layout (Dalal & Triggs 2005):
//   <root>/Train/pos.lst, Train/neg.lst      image paths relative to <root>
//   <root>/Train/annotations/<stem>.txt      PASCAL v1 text annotations of Train/pos
//   <root>/Test/...                          the same for the test split
//   <root>/96X160H96/Train/pos/*.png         training crops, window at (16, 16)
//   <root>/70X134H96/Test/pos/*.png          test crops, window at (3, 3)
// The images themselves are not opened here: a missing image is found, reported and
// counted by the evaluation that reads it.
#pragma once

#include <opencv2/core/types.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "datasets/annotated_image.h"
#include "datasets/list_file.h"

namespace lookout::datasets {

// One PASCAL Annotation Version 1.00 file, e.g.
//   Image filename : "Train/pos/crop_000010.png"
//   Image size (X x Y x C) : 594 x 720 x 3
//   Bounding box for object 1 "PASperson" (Xmin, Ymin) - (Xmax, Ymax) : (261, 109) - (511, 705)
//   # Top left pixel co-ordinates : (0, 0)
// Other lines are not needed and are skipped. Boxes are inclusive pixel ranges, so the
// width is Xmax - Xmin + 1, and they are given in the file's own pixel origin, the "Top
// left pixel co-ordinates" comment: INRIA's files say (0, 0), Penn-Fudan's (1, 1), a file
// without it is taken as (0, 0). `boxes` are converted to this project's convention: x, y
// of the top-left pixel counted from 0 (a Penn-Fudan box (160, 182) - (302, 431) becomes
// x 159, y 181, 143 x 250).
struct PascalAnnotation {
  std::string image_filename;  // as written, relative to the dataset root
  cv::Size image_size;         // (0, 0) when the file gives none
  cv::Point origin;            // the file's top-left pixel co-ordinates
  std::vector<cv::Rect2d> boxes;  // 0-based top-left pixel, width, height
};

// Throws std::runtime_error "file:line: why" for a malformed "Image filename", "Image
// size" or "Bounding box" line, and "file: why" when it cannot be read.
PascalAnnotation ReadPascalAnnotation(const std::filesystem::path& file);

// The split's full images: its pos.lst images with the boxes of their annotation files,
// and its neg.lst images with none. split is "Train" or "Test" (any folder name works).
// A positive image whose annotation file is missing is left out and listed in *problems
// (when given); malformed annotations throw (file:line).
std::vector<AnnotatedImage> ReadInriaImages(const std::filesystem::path& root,
                                            const std::string& split,
                                            std::vector<std::string>* problems = nullptr);

// The split's person crops: <root>/96X160H96/Train/pos for "Train", <root>/70X134H96/
// Test/pos for "Test", sorted by file name (*.png, *.jpg, *.jpeg, *.ppm). The line of each
// entry is its position (1-based). Throws naming the folder when it is absent.
std::vector<ListEntry> ListInriaCrops(const std::filesystem::path& root,
                                      const std::string& split);

}  // namespace lookout::datasets
