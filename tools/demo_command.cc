// `lookout demo`: the main job on built-in defaults, what the README's first command runs.
// Each stage writes its pictures and a line of summary under --out.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>
#include <filesystem>

#include "common/atomic_file.h"
#include "hogcore/hog_extractor.h"
#include "hogcore/hog_render.h"
#include "tools/command.h"

namespace {

void WritePng(const std::filesystem::path& path, const cv::Mat& img) {
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw std::runtime_error(path.string() + ": cannot encode");
  lookout::WriteFileAtomically(path, std::string_view(reinterpret_cast<char*>(png.data()), png.size()));
}

// Stage 1: HOG of one frame of the video, as a picture of its cell histograms.
void HogStage(const std::string& video, const std::filesystem::path& out) {
  cv::VideoCapture cap(video);
  cv::Mat frame;
  for (int i = 0; i < 30 && cap.isOpened(); ++i) cap.read(frame);
  if (frame.empty()) throw std::runtime_error(video + ": cannot read a frame (install opencv-doc)");
  cv::resize(frame, frame, {572, 434});
  const lookout::hog::HogExtractor hog;
  const cv::Mat cells = hog.CellHistograms(frame);
  const cv::Mat glyphs = lookout::hog::RenderCellHistograms(cells, hog.options().bins, {8, 0.6f});
  cv::Mat left = frame(cv::Rect(0, 0, glyphs.cols, glyphs.rows)).clone(), both;
  cv::hconcat(left, glyphs, both);
  WritePng(out / "hog_cells.png", both);
  const auto grid = hog.Compute(frame);
  std::printf("hog: frame 30 of %s at 572x434: %d x %d cells, %d x %d windows of 64x128 "
              "-> %s\n",
              video.c_str(), grid.cells_x(), grid.cells_y(), grid.windows_x(), grid.windows_y(),
              (out / "hog_cells.png").c_str());
}

}  // namespace

LOOKOUT_COMMAND(Demo, "demo", "the main job on built-in defaults (what the README runs)") {
  namespace po = lookout::tools::po;
  std::string video, out;
  po::options_description opts("options");
  opts.add_options()
      ("video", po::value(&video)->default_value("/usr/share/doc/opencv-doc/examples/data/vtest.avi"),
       "camera video (Debian's opencv-doc sample)")
      ("out", po::value(&out)->default_value("demo-out"), "folder for pictures and summaries");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "demo [--out DIR]", opts, vm)) return 0;
  std::filesystem::create_directories(out);
  HogStage(video, out);
  return 0;
}
