#include "datasets/window_sampler.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <random>
#include <stdexcept>

namespace lookout::datasets {

void CropOptions::Validate() const {
  if ((offset.x < 0) != (offset.y < 0))
    throw std::invalid_argument("crop option offset: give both coordinates or neither");
}

void NegativeSampleOptions::Validate() const {
  pyramid.Validate();
  if (windows_per_image < 1)
    throw std::invalid_argument("negative sampling option windows_per_image = " +
                                std::to_string(windows_per_image) + ": must be at least 1");
}

cv::Mat ReadImageForHog(const std::filesystem::path& path) {
  // Checked first so that a missing file is reported once, by our caller, and not also
  // by OpenCV's own warning.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return {};
  cv::Mat img = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (img.empty()) return img;
  if (img.depth() != CV_8U) {
    cv::Mat t;
    img.convertTo(t, CV_8U, img.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
    img = t;
  }
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  else if (img.channels() == 2) cv::extractChannel(img, img, 0);
  return img;
}

std::vector<std::string> ForEachListImage(const std::vector<ListEntry>& entries, size_t chunk,
                                          const std::function<void(size_t, cv::Mat&)>& fn,
                                          const std::function<void(int64_t)>& on_chunk) {
  std::vector<std::string> errors(entries.size());
  for (size_t b = 0; b < entries.size(); b += chunk) {
    const size_t e = std::min(entries.size(), b + chunk);
    tbb::parallel_for(b, e, [&](size_t i) {
      cv::Mat img = ReadImageForHog(entries[i].path);
      if (img.empty()) {
        errors[i] = "missing or unreadable image";
        return;
      }
      try {
        fn(i, img);
      } catch (const std::exception& ex) {
        errors[i] = ex.what();
      }
    });
    if (on_chunk) on_chunk(int64_t(e));
  }
  return errors;
}

cv::Point CropWindowOffset(cv::Size crop, const hog::HogOptions& hog, const CropOptions& o) {
  if (o.offset.x >= 0) return o.offset;
  return {(crop.width - hog.window_width) / 2, (crop.height - hog.window_height) / 2};
}

CropGrid ComputeCropGrid(const cv::Mat& crop, const hog::HogExtractor& extractor,
                         const CropOptions& options) {
  const auto& hog = extractor.options();
  const cv::Point off = CropWindowOffset(crop.size(), hog, options);
  if (off.x < 0 || off.y < 0 || off.x + hog.window_width > crop.cols ||
      off.y + hog.window_height > crop.rows)
    throw std::invalid_argument("crop of " + std::to_string(crop.cols) + "x" +
                                std::to_string(crop.rows) + " cannot hold the " +
                                std::to_string(hog.window_width) + "x" +
                                std::to_string(hog.window_height) + " window at (" +
                                std::to_string(off.x) + ", " + std::to_string(off.y) + ")");
  const int cs = hog.cell_size;
  CropGrid out;
  // The lattice starts at off mod cell, so the window's corner is a cell corner; the
  // pixels around the window still feed its border gradients, as in ComputeWindow.
  extractor.Compute(crop, &out.grid, {off.x % cs, off.y % cs});
  out.cx = off.x / cs;
  out.cy = off.y / cs;
  return out;
}

namespace {

// The per-image results of a parallel pass, in list order: each image's rows, or its error
// among the skipped (with its list line); `available` adds the windows each image holds.
WindowSamples MergeInListOrder(const std::vector<ListEntry>& entries,
                               const std::vector<std::vector<float>>& rows,
                               const std::vector<std::string>& errors,
                               const std::vector<int64_t>* available, int dims) {
  WindowSamples out;
  out.dims = dims;
  for (size_t i = 0; i < entries.size(); ++i) {
    if (!errors[i].empty()) {
      out.skipped.push_back(entries[i].path.string() + " (list line " +
                            std::to_string(entries[i].line) + "): " + errors[i]);
      continue;
    }
    ++out.images;
    if (available) out.available += (*available)[i];
    out.data.insert(out.data.end(), rows[i].begin(), rows[i].end());
  }
  return out;
}

}  // namespace

WindowSamples SamplePositiveWindows(const std::vector<ListEntry>& crops,
                                    const hog::HogExtractor& extractor,
                                    const CropOptions& options,
                                    const ProgressCallback& progress) {
  options.Validate();
  const int dims = extractor.options().DescriptorSize();
  const int per = options.mirror ? 2 : 1;
  std::vector<std::vector<float>> rows(crops.size());
  const auto errors = ForEachListImage(
      crops, 64,
      [&](size_t i, cv::Mat& img) {
        for (int m = 0; m < per; ++m) {
          if (m == 1) cv::flip(img, img, 1);
          const CropGrid g = ComputeCropGrid(img, extractor, options);
          const auto d = g.grid.WindowDescriptor(g.cx, g.cy);
          rows[i].insert(rows[i].end(), d.begin(), d.end());
        }
      },
      [&](int64_t done) {
        if (progress) progress({"positive windows", done, int64_t(crops.size())});
      });
  WindowSamples out = MergeInListOrder(crops, rows, errors, nullptr, dims);
  out.available = out.rows();
  return out;
}

WindowSamples SampleNegativeWindows(const std::vector<ListEntry>& images,
                                    const hog::HogExtractor& extractor,
                                    const NegativeSampleOptions& options,
                                    const ProgressCallback& progress) {
  options.Validate();
  const auto& hog = extractor.options();
  const int dims = hog.DescriptorSize();
  const int per = options.mirror ? 2 : 1;
  std::vector<std::vector<float>> rows(images.size());
  std::vector<int64_t> available(images.size(), 0);
  const auto errors = ForEachListImage(
      images, 32,
      [&](size_t i, cv::Mat& img) {
        for (int m = 0; m < per; ++m) {
          if (m == 1) cv::flip(img, img, 1);
          const int64_t n = hog::CountPyramidWindows(img.size(), hog, options.pyramid);
          available[i] += n;
          if (n == 0) continue;
          // Draw k distinct window indices (over all levels, largest first, row-major
          // within a level) from a generator keyed by seed and list position.
          std::mt19937_64 rng(options.seed * 0x9E3779B97F4A7C15ull + i * 2 + m);
          const int64_t k = std::min<int64_t>(n, options.windows_per_image);
          std::vector<int64_t> pick;
          if (k == n) {
            for (int64_t j = 0; j < n; ++j) pick.push_back(j);
          } else {
            // Floyd's algorithm: k distinct values of [0, n) in k draws.
            for (int64_t j = n - k; j < n; ++j) {
              const int64_t t = std::uniform_int_distribution<int64_t>(0, j)(rng);
              pick.push_back(std::find(pick.begin(), pick.end(), t) == pick.end() ? t : j);
            }
            std::sort(pick.begin(), pick.end());
          }
          int64_t base = 0;
          size_t next = 0;
          hog::ForEachPyramidLevel(img, extractor, options.pyramid,
                              [&](double, const hog::HogGrid& g) {
            const int64_t count = int64_t(g.windows_x()) * g.windows_y();
            for (; next < pick.size() && pick[next] < base + count; ++next) {
              const int64_t local = pick[next] - base;
              const auto d = g.WindowDescriptor(int(local % g.windows_x()),
                                                int(local / g.windows_x()));
              rows[i].insert(rows[i].end(), d.begin(), d.end());
            }
            base += count;
          });
        }
      },
      [&](int64_t done) {
        if (progress) progress({"negative windows", done, int64_t(images.size())});
      });
  return MergeInListOrder(images, rows, errors, &available, dims);
}

}  // namespace lookout::datasets
