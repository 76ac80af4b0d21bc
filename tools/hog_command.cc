// `lookout hog`: HOG features as .npy float32 arrays (rows = samples) and pictures.
//   --list FILE --root DIR --output F.npy one row per crop (window at --offset, 16,16)
//   --image FILE --output F.npy          one row per window of the dense grid (stride =
//                                        cell), row-major, or one row with --at X,Y
//   --picture F.png                      the image's cell histograms as a picture
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <iostream>

#include "common/atomic_file.h"
#include "common/image_file.h"
#include "common/npy.h"
#include "common/progress.h"
#include "datasets/list_file.h"
#include "hogcore/hog_extractor.h"
#include "hogcore/hog_render.h"
#include "tools/command.h"
#include "tools/hog_flags.h"

namespace {

using lookout::tools::UsageError;

cv::Point ParsePoint(const std::string& text, const std::string& flag) {
  int x = 0, y = 0;
  char comma = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &x, &comma, &y, &extra) != 3 || comma != ',' ||
      x < 0 || y < 0)
    throw UsageError("--" + flag + " '" + text + "': expected X,Y with non-negative integers");
  return {x, y};
}

cv::Mat ReadImage(const std::string& path) {
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error(path + ": cannot read image (missing or corrupt)");
  return img;
}

int RunList(const lookout::hog::HogExtractor& hog, const std::string& list,
            const std::string& root, cv::Point offset, const std::string& out,
            const std::string& rows_file) {
  const auto entries = lookout::datasets::ReadListFile(list, root);
  const auto& o = hog.options();
  const size_t d = size_t(o.DescriptorSize());
  std::vector<float> data;
  data.reserve(entries.size() * d);
  std::string rows;
  size_t skipped = 0;
  lookout::ConsoleProgress progress;
  for (size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    progress({"hog " + list, int64_t(i + 1), int64_t(entries.size())});
    const cv::Mat img = cv::imread(e.path.string(), cv::IMREAD_COLOR);
    std::string why;
    if (img.empty())
      why = "cannot read image (missing or corrupt)";
    else if (offset.x + o.window_width > img.cols || offset.y + o.window_height > img.rows)
      why = "image " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
            " is smaller than the window at offset";
    if (!why.empty()) {
      std::cerr << list << ":" << e.line << ": skipped " << e.path.string() << ": " << why
                << "\n";
      ++skipped;
      continue;
    }
    const auto f = hog.ComputeWindow(img, offset);
    data.insert(data.end(), f.begin(), f.end());
    rows += e.path.string() + "\n";
  }
  progress.Finish();
  const size_t n = data.size() / d;
  if (n == 0) throw std::runtime_error(list + ": no usable image (" + std::to_string(skipped) +
                                       " skipped)");
  lookout::WriteNpyFloat32(out, data, n, d);
  if (!rows_file.empty()) lookout::WriteFileAtomically(rows_file, rows);
  std::printf("wrote %s: %zu x %zu float32 (%zu images, %zu skipped)\n", out.c_str(), n, d, n,
              skipped);
  return 0;
}

}  // namespace

LOOKOUT_COMMAND(Hog, "hog", "HOG features of crops or of every window of an image (.npy)") {
  namespace po = lookout::tools::po;
  std::string list, root, image, out, at, offset, picture, rows_file;
  po::options_description opts("options");
  opts.add_options()
      ("list", po::value(&list), "FILE: list file of crops, one path per line")
      ("root", po::value(&root)->default_value("."), "DIR: folder the list's paths are relative to")
      ("offset", po::value(&offset)->default_value("16,16"),
       "X,Y: window offset in each crop [px] (INRIA H96 crops: 16,16)")
      ("rows", po::value(&rows_file), "FILE: with --list, write the path of each output row here")
      ("image", po::value(&image), "FILE: one image, every window of the dense grid")
      ("at", po::value(&at), "X,Y: with --image, only the window whose top-left pixel is there [px]")
      ("output", po::value(&out), "FILE: the .npy to write (float32, rows = samples)")
      ("picture", po::value(&picture), "FILE: with --image, write the cell histograms as a PNG");
  lookout::tools::AddHogFlags(opts);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(
          argc, argv,
          "hog (--list FILE --root DIR | --image FILE) [--output FILE.npy] [--picture FILE.png]",
          opts, vm, nullptr, {{"out", "output", "a file", nullptr}}))
    return 0;
  lookout::tools::RequireOneOf(vm, {"list", "image"});
  if (vm.count("list") && (vm.count("at") || vm.count("picture")))
    throw UsageError("--at and --picture go with --image, not --list");
  if (vm.count("list") && out.empty()) throw UsageError("--list needs --output FILE.npy");
  if (vm.count("image") && out.empty() && picture.empty())
    throw UsageError("--image needs --output FILE.npy and/or --picture FILE.png");
  const lookout::hog::HogExtractor hog(lookout::tools::HogOptionsFromFlags(vm));
  if (vm.count("list")) return RunList(hog, list, root, ParsePoint(offset, "offset"), out, rows_file);

  const cv::Mat img = ReadImage(image);
  const auto& o = hog.options();
  if (img.cols < o.window_width || img.rows < o.window_height)
    throw std::runtime_error(image + ": image " + std::to_string(img.cols) + "x" +
                             std::to_string(img.rows) + " is smaller than the " +
                             std::to_string(o.window_width) + "x" +
                             std::to_string(o.window_height) + " window");
  if (!picture.empty()) {
    const cv::Mat cells = hog.CellHistograms(img);
    const cv::Mat glyphs = lookout::hog::RenderCellHistograms(cells, o.bins);
    cv::Mat left;
    cv::resize(img(cv::Rect(0, 0, cells.cols / o.bins * o.cell_size, cells.rows * o.cell_size)),
               left, glyphs.size(), 0, 0, cv::INTER_NEAREST);
    cv::Mat both;
    cv::hconcat(left, glyphs, both);
    lookout::WriteImageAtomically(picture, both);
    std::printf("wrote %s: %dx%d cells\n", picture.c_str(), cells.cols / o.bins, cells.rows);
  }
  if (out.empty()) return 0;
  const size_t d = size_t(o.DescriptorSize());
  if (vm.count("at")) {
    const cv::Point p = ParsePoint(at, "at");
    if (p.x + o.window_width > img.cols || p.y + o.window_height > img.rows)
      throw UsageError("--at " + at + ": the window does not fit in the " +
                       std::to_string(img.cols) + "x" + std::to_string(img.rows) + " image");
    lookout::WriteNpyFloat32(out, hog.ComputeWindow(img, p), 1, d);
    std::printf("wrote %s: 1 x %zu float32\n", out.c_str(), d);
    return 0;
  }
  const lookout::hog::HogGrid grid = hog.Compute(img);
  const size_t n = size_t(grid.windows_x()) * grid.windows_y();
  std::vector<float> data(n * d);
  float* p = data.data();
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx, p += d) grid.WindowDescriptor(cx, cy, p);
  lookout::WriteNpyFloat32(out, data, n, d);
  std::printf("wrote %s: %zu x %zu float32 (%d x %d windows, row-major, stride %d px)\n",
              out.c_str(), n, d, grid.windows_x(), grid.windows_y(), o.cell_size);
  return 0;
}
