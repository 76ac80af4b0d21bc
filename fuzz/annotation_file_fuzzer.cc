// Annotation files: CSV and JSON (datasets/annotation_file.h) and PASCAL v1 text
// (datasets/inria_dataset.h). The first byte picks the format, the rest is the file.
#include <exception>

#include "datasets/annotation_file.h"
#include "datasets/inria_dataset.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int format = data[0] % 3;
  try {
    if (format == 2) {
      const auto a = lookout::datasets::ReadPascalAnnotation(
          lookout::fuzz::WriteInput(data + 1, size - 1, "annotation.txt"));
      (void)a;
    } else {
      const auto v = lookout::datasets::ReadAnnotationFile(
          lookout::fuzz::WriteInput(data + 1, size - 1, format == 0 ? "boxes.csv" : "boxes.json"),
          "/nonexistent-root");
      (void)v;
    }
  } catch (const std::exception&) {
  }
  return 0;
}
