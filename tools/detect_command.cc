// `lookout detect`: the runtime pedestrian detector on an image, a folder of images, a
// video file or a camera index. Writes annotated images (or an annotated video) with
// --out, JSON lines of detections with --jsonl (written and flushed frame by frame; '-':
// stdout, the report lines then go to stderr); the last line printed is "N frames/s", the
// detector's own rate (decoding and drawing excluded; the end-to-end rate is the line
// before). SIGINT / SIGTERM stop after the frame in progress, with the report printed.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <climits>
#include <cstdlib>
#include <iostream>
#include <set>
#include <sstream>

#include "common/atomic_file.h"
#include "common/image_file.h"
#include "common/output_stream.h"
#include "tools/command.h"
#include "tools/detector_flags.h"
#include "tools/hog_flags.h"
#include "tools/interrupt.h"

namespace {

namespace fs = std::filesystem;
using lookout::tools::UsageError;

// Frames from one of the four kinds of input, decided from PATH: an integer is a camera
// index, a folder is its images in name order, a file is an image if OpenCV reads it as
// one, a video otherwise.
class FrameSource {
 public:
  explicit FrameSource(const std::string& path) : path_(path) {
    const bool digits = !path.empty() && std::all_of(path.begin(), path.end(), ::isdigit);
    if (digits) {
      video_ = true;
      if (!cap_.open(std::stoi(path))) throw std::runtime_error("camera " + path + ": cannot open");
      return;
    }
    if (fs::is_directory(path)) {
      for (const auto& e : fs::directory_iterator(path)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm" ||
            ext == ".pgm" || ext == ".tif" || ext == ".tiff")
          images_.push_back(e.path());
      }
      std::sort(images_.begin(), images_.end());
      if (images_.empty()) throw std::runtime_error(path + ": no images in folder");
      return;
    }
    if (!fs::exists(path)) throw std::runtime_error(path + ": no such file");
    if (cv::haveImageReader(path)) {
      images_.push_back(path);
      return;
    }
    video_ = true;
    if (!cap_.open(path)) throw std::runtime_error(path + ": cannot open as image or video");
  }

  bool video() const { return video_; }
  double fps() const { return video_ ? cap_.get(cv::CAP_PROP_FPS) : 0; }

  // Next frame and its name; false at the end. Unreadable images are reported, counted
  // and skipped.
  bool Next(cv::Mat* frame, std::string* name) {
    if (video_) {
      if (!cap_.read(*frame)) return false;
      *name = "frame " + std::to_string(index_++);
      return true;
    }
    while (next_image_ < images_.size()) {
      const fs::path& p = images_[next_image_++];
      *frame = cv::imread(p.string(), cv::IMREAD_COLOR);
      if (!frame->empty()) {
        *name = p.filename().string();
        return true;
      }
      std::cerr << p.string() << ": skipped: cannot read image\n";
      ++skipped_;
    }
    return false;
  }
  int skipped() const { return skipped_; }

 private:
  std::string path_;
  bool video_ = false;
  cv::VideoCapture cap_;
  std::vector<fs::path> images_;
  size_t next_image_ = 0;
  int index_ = 0;
  int skipped_ = 0;
};

void Draw(cv::Mat& img, const std::vector<lookout::Detection>& dets) {
  for (const auto& d : dets) {
    cv::rectangle(img, d.box, cv::Scalar(0, 255, 0), 2);
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", d.score);
    cv::putText(img, text, d.box.tl() + cv::Point2d(2, 12), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
  }
}

}  // namespace

LOOKOUT_COMMAND(Detect, "detect", "detect pedestrians in an image, folder, video or camera") {
  namespace po = lookout::tools::po;
  std::string input, size, json_path, out_dir, save_frames;
  int max_frames = 0;
  po::options_description opts("options");
  opts.add_options()
      ("input", po::value(&input)->required(), "PATH: image, folder of images, video file or camera index")
      ("max-frames", po::value(&max_frames)->default_value(0), "stop after N frames [frames] (0: all)")
      ("size", po::value(&size), "WxH: resize frames first [px] (572x434: the paper's size)")
      ("jsonl", po::value(&json_path), "FILE: write JSON lines of detections, one line per frame, as they come ('-': stdout)")
      ("out", po::value(&out_dir), "DIR: folder for annotated images (or detections.avi for a video)")
      ("save-frames", po::value(&save_frames),
       "N,M,...: with --out and a video, also write these frames (0-based) as annotated "
       "frame_NNNNNN.det.jpg, as docs/DETECTION.md's");
  lookout::tools::AddDetectorFlags(opts);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(
          argc, argv,
          "detect --model FILE --input PATH [--threads N] [--max-frames N] [--size WxH] "
          "[--jsonl FILE] [--out DIR]",
          opts, vm, nullptr, {{"json", "jsonl", "JSON lines of detections", nullptr}}))
    return 0;
  if (max_frames < 0) throw UsageError("--max-frames must be >= 0");
  std::set<int> saved;
  if (!save_frames.empty()) {
    if (out_dir.empty()) throw UsageError("--save-frames goes with --out");
    std::stringstream list(save_frames);
    for (std::string item; std::getline(list, item, ',');) {
      char* end = nullptr;
      const long v = std::strtol(item.c_str(), &end, 10);
      if (item.empty() || *end != '\0' || v < 0 || v > INT32_MAX)
        throw UsageError("--save-frames '" + save_frames + "': '" + item +
                         "' is not a frame number (0-based, comma-separated)");
      saved.insert(int(v));
    }
  }
  int w = 0, h = 0;
  if (!size.empty()) lookout::tools::ParseSize(size, "size", &w, &h);
  lookout::cascade::CascadeRule rule;
  const auto detector = lookout::tools::MakeDetector(vm, &rule);
  FrameSource source(input);
  if (!out_dir.empty()) fs::create_directories(out_dir);
  lookout::LineWriter jsonl;
  if (!json_path.empty()) jsonl = lookout::LineWriter(json_path);
  // The report goes where the JSON lines do not.
  std::FILE* report = lookout::IsStandardOutput(json_path) ? stderr : stdout;
  lookout::tools::InstallInterruptHandler();
  cv::VideoWriter writer;
  cv::Mat frame;
  std::string name;
  int frames = 0;
  int64_t detections = 0;
  double detect_s = 0;
  const auto start = std::chrono::steady_clock::now();
  while ((max_frames == 0 || frames < max_frames) && !lookout::tools::Interrupted() &&
         source.Next(&frame, &name)) {
    if (w > 0) cv::resize(frame, frame, {w, h}, 0, 0, cv::INTER_AREA);
    const auto t0 = std::chrono::steady_clock::now();
    const auto dets = detector.Detect(frame);
    detect_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++frames;
    detections += int64_t(dets.size());
    if (!json_path.empty()) {
      nlohmann::json line = {{"frame", frames - 1}, {"source", name},
                             {"width", frame.cols}, {"height", frame.rows}};
      line["detections"] = nlohmann::json::array();
      for (const auto& d : dets)
        line["detections"].push_back({{"x", d.box.x}, {"y", d.box.y}, {"w", d.box.width},
                                      {"h", d.box.height}, {"score", d.score},
                                      {"scale", d.scale},
                                      {"window", {d.window.x, d.window.y, d.window.width, d.window.height}}});
      jsonl.Write(line.dump());
    }
    if (!out_dir.empty()) {
      Draw(frame, dets);
      if (source.video()) {
        if (!writer.isOpened()) {
          const auto path = (fs::path(out_dir) / "detections.avi").string();
          const double fps = source.fps() > 0 ? source.fps() : 25.0;
          if (!writer.open(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, frame.size()))
            throw std::runtime_error(path + ": cannot open video for writing");
        }
        writer.write(frame);
        if (saved.count(frames - 1)) {
          char file[32];
          std::snprintf(file, sizeof file, "frame_%06d.det.jpg", frames - 1);
          lookout::WriteImageAtomically(fs::path(out_dir) / file, frame);
        }
      } else {
        lookout::WriteImageAtomically(fs::path(out_dir) / (fs::path(name).stem().string() + ".det.png"),
                                      frame);
      }
    }
  }
  if (frames == 0) throw std::runtime_error(input + ": no frame could be read");
  if (lookout::tools::Interrupted()) std::fprintf(stderr, "interrupted after %d frames\n", frames);
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(report, "%d frames, %lld detections, rule %s, %d thread(s)%s\n", frames,
              (long long)detections, rule == lookout::cascade::CascadeRule::kWeighted ? "weighted" : "classical",
              detector.options().threads,
              source.skipped() ? (", " + std::to_string(source.skipped()) + " skipped").c_str() : "");
  if (rule == lookout::cascade::CascadeRule::kWeighted)
    std::fprintf(report, "weighted score: %s\n", lookout::cascade::WeightedScoreName(detector.cascade()->weighted_score()));
  std::fprintf(report, "end to end (decode, resize, detect, write): %.1f frames/s\n", frames / total_s);
  std::fprintf(report, "%.1f frames/s\n", frames / detect_s);
  return 0;
}
