#include "train/training_data.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "datasets/list_file.h"
#include "hogcore/hog_extractor.h"

namespace lookout::train {

uint64_t Fnv1a(const void* data, size_t size, uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

cv::Point PositiveWindowCorner(cv::Size crop, const hog::HogOptions& hog) {
  return {(crop.width - hog.window_width) / 2, (crop.height - hog.window_height) / 2};
}

namespace {

struct Decoded {
  cv::Mat image;
  std::string error;
  uint64_t hash = 0;
};

Decoded Decode(const std::filesystem::path& path) {
  Decoded d;
  std::string bytes;
  try {
    bytes = ReadFile(path);
  } catch (const std::exception& e) {
    d.error = "cannot be read";
    return d;
  }
  d.hash = Fnv1a(bytes.data(), bytes.size());
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8UC1, bytes.data());
    d.image = cv::imdecode(buf, cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception&) {
    d.image.release();
  }
  if (d.image.empty()) {
    d.error = "not a decodable image";
  } else if (d.image.depth() != CV_8U || (d.image.channels() != 1 && d.image.channels() != 3)) {
    d.error = "not an 8-bit grey or colour image";
    d.image.release();
  }
  return d;
}

std::string ListSkipped(const std::vector<SkippedFile>& s) {
  std::ostringstream o;
  for (size_t i = 0; i < s.size() && i < 10; ++i) o << "\n  " << s[i].path << ": " << s[i].reason;
  if (s.size() > 10) o << "\n  ... and " << s.size() - 10 << " more";
  return o.str();
}

void Report(const ProgressCallback& cb, const char* what, int64_t done, int64_t total) {
  if (cb) cb({what, done, total});
}

}  // namespace

std::string TrainingData::Describe(const TrainOptions& o) const {
  std::ostringstream s;
  s << "positives " << o.pos_list.string() << " (" << positive_files << " files, "
    << num_positives << " windows" << (o.mirror_positives ? " with mirrors" : "")
    << "); negatives " << o.neg_list.string() << " (" << negative_images.size()
    << " images" << (o.mirror_negatives ? " and their mirrors" : "") << ")";
  if (!part_images.empty())
    s << "; part negatives: up to " << o.part_negative_share << " of each stage's, from "
      << part_images.size() << " cuts of the positive crops";
  s << "; skipped "
    << skipped.size() << "; content hash " << std::hex << hash;
  return s.str();
}

PositiveWindows LoadPositiveWindows(const std::filesystem::path& list,
                                    const std::filesystem::path& root, const hog::HogOptions& ho,
                                    bool mirror, int max_files, const ProgressCallback& progress,
                                    int jitter_px, bool want_parts) {
  const auto entries = datasets::ReadListFile(list, root);
  size_t npos = entries.size();
  if (max_files > 0 && static_cast<size_t>(max_files) < npos) npos = max_files;
  const hog::HogExtractor hog(ho);
  PositiveWindows out;
  const int D = ho.DescriptorSize();
  out.descriptor_size = D;
  const int per = mirror ? 2 : 1;
  // Per file and side: the centred window, then the shifted ones that fit.
  std::vector<std::vector<std::vector<float>>> desc(npos * per);
  std::vector<std::string> errors(npos);
  std::vector<uint64_t> hashes(npos);
  std::vector<std::vector<cv::Mat>> parts(want_parts ? npos : 0);
  Report(progress, "checking positives", 0, npos);
  tbb::parallel_for(size_t(0), npos, [&](size_t i) {
    Decoded d = Decode(entries[i].path);
    hashes[i] = d.hash;
    if (!d.error.empty()) {
      errors[i] = d.error;
    } else if (d.image.cols < ho.window_width || d.image.rows < ho.window_height) {
      errors[i] = "image " + std::to_string(d.image.cols) + "x" + std::to_string(d.image.rows) +
                  " is smaller than the " + std::to_string(ho.window_width) + "x" +
                  std::to_string(ho.window_height) + " window";
    } else {
      auto windows = [&](const cv::Mat& img, std::vector<std::vector<float>>* out) {
        const cv::Point c = PositiveWindowCorner(img.size(), ho);
        out->push_back(hog.ComputeWindow(img, c));
        if (jitter_px <= 0) return;
        const cv::Point shifts[4] = {{-jitter_px, 0}, {jitter_px, 0}, {0, -jitter_px}, {0, jitter_px}};
        for (const cv::Point& s : shifts) {
          const cv::Point p = c + s;
          if (p.x >= 0 && p.y >= 0 && p.x + ho.window_width <= img.cols &&
              p.y + ho.window_height <= img.rows)
            out->push_back(hog.ComputeWindow(img, p));
        }
      };
      windows(d.image, &desc[i * per]);
      if (want_parts) parts[i] = PartNegativeImages(d.image, ho);
      if (mirror) {
        cv::Mat m;
        cv::flip(d.image, m, 1);
        windows(m, &desc[i * per + 1]);
      }
    }
  });
  Report(progress, "checking positives", npos, npos);
  uint64_t h = Fnv1a("lookout-positives-1", 19);
  for (size_t i = 0; i < npos; ++i) {
    h = Fnv1a(&hashes[i], sizeof hashes[i], h);
    if (!errors[i].empty()) {
      out.skipped.push_back({entries[i].path.string(), errors[i]});
      continue;
    }
    ++out.files;
    if (want_parts)
      for (cv::Mat& c : parts[i]) out.part_images.push_back(std::move(c));
    for (int m = 0; m < per; ++m) {
      for (const auto& w : desc[i * per + m]) {
        out.descriptors.insert(out.descriptors.end(), w.begin(), w.end());
        ++out.count;
      }
      std::vector<std::vector<float>>().swap(desc[i * per + m]);
    }
  }
  const int32_t flags[2] = {mirror, static_cast<int32_t>(npos)};
  out.hash = Fnv1a(flags, sizeof flags, h);
  // Written only when used, so that earlier runs' hashes (and --resume) stay valid.
  if (jitter_px > 0) out.hash = Fnv1a(&jitter_px, sizeof jitter_px, out.hash);
  return out;
}

std::vector<cv::Mat> PartNegativeImages(const cv::Mat& crop, const hog::HogOptions& ho) {
  const cv::Point corner = PositiveWindowCorner(crop.size(), ho);
  // The person: the window's middle 0.75 of its height (H96).
  const double top = corner.y + ho.window_height / 8.0;
  const double height = 0.75 * ho.window_height;
  const int upper_end = static_cast<int>(std::floor(top + kPartNegativeFraction * height));
  const int lower_begin = static_cast<int>(std::ceil(top + (1 - kPartNegativeFraction) * height));
  std::vector<cv::Mat> cuts;
  if (upper_end > 0) cuts.push_back(crop.rowRange(0, std::min(upper_end, crop.rows)).clone());
  if (lower_begin < crop.rows) cuts.push_back(crop.rowRange(std::max(lower_begin, 0), crop.rows).clone());
  return cuts;
}

TrainingData LoadTrainingData(const TrainOptions& o, const ProgressCallback& progress) {
  o.Validate();
  const auto neg_entries = datasets::ReadListFile(o.neg_list, o.neg_root);
  PositiveWindows pw = LoadPositiveWindows(o.pos_list, o.pos_root, o.hog, o.mirror_positives,
                                           o.num_positives, progress, o.positive_jitter_px,
                                           o.part_negative_share > 0);
  TrainingData data;
  data.descriptor_size = pw.descriptor_size;
  data.num_positives = pw.count;
  data.positives = std::move(pw.descriptors);
  data.positive_files = pw.files;
  data.part_images = std::move(pw.part_images);
  data.skipped = std::move(pw.skipped);
  uint64_t h = pw.hash;
  if (data.num_positives < o.min_positives)
    throw std::runtime_error(
        "too few positives: " + std::to_string(data.num_positives) + " usable windows from " +
        o.pos_list.string() + " (" + std::to_string(data.skipped.size()) +
        " files skipped), at least " + std::to_string(o.min_positives) +
        " needed (--min-positives) for the stage thresholds to keep a hit rate of " +
        std::to_string(o.min_hit_rate) + ListSkipped(data.skipped));

  // Negatives: decoded in parallel, kept in list order.
  std::vector<Decoded> neg(neg_entries.size());
  Report(progress, "checking negatives", 0, neg.size());
  tbb::parallel_for(size_t(0), neg.size(), [&](size_t i) { neg[i] = Decode(neg_entries[i].path); });
  Report(progress, "checking negatives", neg.size(), neg.size());
  const size_t pos_skipped = data.skipped.size();
  for (size_t i = 0; i < neg.size(); ++i) {
    h = Fnv1a(&neg[i].hash, sizeof neg[i].hash, h);
    if (!neg[i].error.empty()) {
      data.skipped.push_back({neg_entries[i].path.string(), neg[i].error});
    } else if (neg[i].image.cols < o.hog.window_width || neg[i].image.rows < o.hog.window_height) {
      if (o.neg_scale_max * std::min(double(neg[i].image.cols) / o.hog.window_width,
                                     double(neg[i].image.rows) / o.hog.window_height) < 1.0)
        data.skipped.push_back({neg_entries[i].path.string(),
                                "too small for one window even at the largest scale"});
      else
        data.negative_images.push_back(neg[i].image);
    } else {
      data.negative_images.push_back(neg[i].image);
    }
  }
  if (data.negative_images.empty())
    throw std::runtime_error("no usable negative image in " + o.neg_list.string() + " (" +
                             std::to_string(data.skipped.size() - pos_skipped) + " skipped)" +
                             ListSkipped({data.skipped.begin() + pos_skipped, data.skipped.end()}));
  data.hash = h;
  return data;
}

}  // namespace lookout::train
