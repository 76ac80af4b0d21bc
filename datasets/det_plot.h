// DET curves (miss rate against false positives per window or per image) as a PNG drawn
// with OpenCV on log-log axes, several detectors in one plot, and as CSV.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lookout::datasets {

struct DetPoint {
  double false_positives = 0;  // per window (FPPW) or per image (FPPI)
  double miss_rate = 1;
};

struct DetCurve {
  std::string label;             // legend text, e.g. "dt-svm (MR@1e-4 FPPW = 0.21)"
  std::vector<DetPoint> points;  // in order of falling threshold
};

struct DetPlotOptions {
  std::string title;
  std::string x_label = "false positives per window (FPPW)";
  double x_min = 1e-6, x_max = 1e-1;  // decades; both > 0, x_min < x_max
  double y_min = 1e-2, y_max = 1.0;   // miss rate axis, log scale
  int width = 900, height = 680;      // pixels
  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

// Draws the curves as staircases (the miss rate holds until the next corner), clipped to
// the axes; points with zero false positives or zero miss rate are drawn at the axis
// edge. Writes a PNG atomically; throws std::runtime_error naming the file on failure.
void WriteDetPlot(const std::filesystem::path& png, const std::vector<DetCurve>& curves,
                  const DetPlotOptions& options);

// "curve,false_positives,miss_rate" rows, one per point; written atomically.
void WriteDetCsv(const std::filesystem::path& csv, const std::vector<DetCurve>& curves);

}  // namespace lookout::datasets
