// `lookout bench hog`: dense HOG of every 64x128 window at stride 8, lookout against
// cv::HOGDescriptor::compute over the same windows, one thread, in the same run.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>
#include <iostream>

#include "common/timing.h"
#include "hogcore/hog_extractor.h"
#include "tools/command.h"

namespace {

cv::Mat BenchFrame(const std::string& video, int frame) {
  cv::VideoCapture cap(video);
  cv::Mat img;
  for (int i = 0; i <= frame && cap.isOpened(); ++i) cap.read(img);
  if (img.empty())
    throw std::runtime_error(video + ": cannot read frame " + std::to_string(frame) +
                             " (give --video FILE)");
  return img;
}

}  // namespace

LOOKOUT_COMMAND(BenchHog, "bench hog",
                "dense HOG of all 64x128 windows vs cv::HOGDescriptor::compute (1 thread)") {
  namespace po = lookout::tools::po;
  std::string video;
  int runs = 0;
  po::options_description opts("options");
  opts.add_options()
      ("video", po::value(&video)->default_value("/usr/share/doc/opencv-doc/examples/data/vtest.avi"),
       "FILE: video whose frame 10 is resized to each size")
      ("runs", po::value(&runs)->default_value(15), "timed runs per case (median reported)");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "bench hog [--video FILE] [--runs N]", opts, vm))
    return 0;
  if (runs < 1) throw lookout::tools::UsageError("--runs must be at least 1");
  cv::setNumThreads(1);
  const cv::Mat frame = BenchFrame(video, 10);
  std::printf("lookout bench hog: every 64x128 window at stride 8, one thread, median of %d runs\n",
              runs);
  std::printf("%-10s %-28s %8s %12s %12s %8s\n", "size", "lookout mode", "windows", "lookout ms",
              "opencv ms", "ratio");
  for (cv::Size size : {cv::Size(572, 434), cv::Size(1920, 1080)}) {
    cv::Mat img;
    cv::resize(frame, img, size, 0, 0, cv::INTER_LINEAR);
    cv::HOGDescriptor cvhog;  // 64x128, 16x16 blocks, 8x8 stride and cells, 9 bins
    std::vector<float> cv_desc;
    const auto cv_t = lookout::TimeRuns([&] { cvhog.compute(img, cv_desc, {8, 8}, {0, 0}); }, runs);
    const size_t windows = cv_desc.size() / 3780;
    struct Case {
      const char* name;
      lookout::hog::HogOptions options;
      bool gather;
    };
    const Case cases[] = {
        {"default, grid only", {}, false},
        {"default, grid + all windows", {}, true},
        {"opencv-compat, grid only", lookout::hog::HogOptions::OpenCvCompatible(), false},
        {"opencv-compat, grid + all", lookout::hog::HogOptions::OpenCvCompatible(), true},
    };
    for (const Case& c : cases) {
      const lookout::hog::HogExtractor hog(c.options);
      lookout::hog::HogGrid grid;
      std::vector<float> all;
      const auto t = lookout::TimeRuns(
          [&] {
            hog.Compute(img, &grid);
            if (!c.gather) return;
            all.resize(size_t(grid.windows_x()) * grid.windows_y() * 3780);
            float* out = all.data();
            for (int cy = 0; cy < grid.windows_y(); ++cy)
              for (int cx = 0; cx < grid.windows_x(); ++cx, out += 3780)
                grid.WindowDescriptor(cx, cy, out);
          },
          runs);
      const size_t ours = size_t(grid.windows_x()) * grid.windows_y();
      if (ours != windows)
        throw std::runtime_error("window counts differ: lookout " + std::to_string(ours) +
                                 ", OpenCV " + std::to_string(windows));
      std::printf("%4dx%-5d %-28s %8zu %12.2f %12.2f %7.1fx\n", size.width, size.height, c.name,
                  windows, t.median_s * 1e3, cv_t.median_s * 1e3, cv_t.median_s / t.median_s);
    }
  }
  return 0;
}
