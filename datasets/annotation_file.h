// Plain annotation files for full images with people and ignore regions, for
// image-level evaluation on any data set. Two equivalent forms, chosen by extension:
//
// CSV (.csv): a header line "image,x,y,width,height,label", then one line per box;
//   label is "person" or "ignore"; an image with no box has one line with the four
//   numbers and the label empty ("street.png,,,,,"). '#' lines and blank lines are
//   skipped. Images appear in order of first mention.
// JSON (.json): {"images": [{"file": "street.png", "boxes": [[x, y, w, h], ...],
//   "ignore": [[x, y, w, h], ...]}, ...]}; "boxes" and "ignore" may be left out.
//
// PASCAL v1 (.lst, or a folder): the annotation files of INRIA Person and Penn-Fudan
//   (inria_dataset.h's ReadPascalAnnotation), one image each, every box a person. A .lst
//   names one file per line, relative to the .lst's folder ('#' and blank lines skipped;
//   errors say list:line); a folder gives its *.txt files in name order. Their "Image
//   filename" lines are relative to `image_root`: by default the .lst's folder (Penn-Fudan's
//   annotations.lst lies at the data set's root), or the folder itself.
//
// Box units are pixels, x/y the top-left corner; width and height > 0. Relative image
// paths are taken from `image_root` (the annotation file's folder when empty).
// Any malformed entry throws std::runtime_error naming the file and the line (CSV) or
// the line and the JSON element (JSON).
#pragma once

#include <filesystem>
#include <vector>

#include "datasets/annotated_image.h"

namespace lookout::datasets {

std::vector<AnnotatedImage> ReadAnnotationFile(const std::filesystem::path& file,
                                               const std::filesystem::path& image_root = {});

}  // namespace lookout::datasets
