#include "detect/vision/pedestrian_detector.h"

#include <opencv2/core.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include <time.h>

namespace lookout::vision {
namespace {

[[noreturn]] void Bad(const std::string& field, const std::string& value, const std::string& why) {
  throw std::invalid_argument("detector option " + field + " = " + value + ": " + why);
}

// One pyramid level's scratch: its HOG grid, resized image and window batch, reused frame
// to frame.
struct Scratch {
  hog::HogGrid grid;
  hog::PyramidScratch pyramid;  // resized image, exact cells of approximated levels
  std::vector<cv::Point> cells;
  std::vector<cascade::WindowResult> results;
  std::vector<float> scores;
  // mirror_average: the level's mirror, its image, the mirrored windows and their results.
  hog::HogGrid mirror;
  cv::Mat mirror_image;
  std::vector<cv::Point> mirror_cells;
  std::vector<cascade::WindowResult> mirror_results;
  std::vector<float> mirror_scores;
  // A verifying scorer: the accepted windows sent to Verify, and their places in the batch.
  std::vector<cv::Point> verify_cells;
  std::vector<cv::Rect2d> verify_windows;
  std::vector<float> verify_scores;
  std::vector<size_t> verify_index;
};

// Windows per EvaluateMany batch (whole rows until at least this many): in practice a
// whole level, which keeps the few survivors of the later stages several vector lanes wide
// (4-row batches of >= 256 windows cost 1.1 ms of evaluation per frame against 0.65 ms:
// docs/notes/eval_speed.md).
constexpr size_t kBatchWindows = 100000;

// Thread CPU time, seconds (phase measurements only).
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct LevelResult {
  std::vector<Detection> detections;
  DetectionStats stats;
};

}  // namespace

void DetectorOptions::Validate(const hog::HogOptions& hog) const {
  if (!(scale_step > 1.0 && scale_step < 4.0))
    Bad("scale_step", std::to_string(scale_step), "must be in (1, 4)");
  if (stride < hog.cell_size || stride % hog.cell_size != 0)
    Bad("stride", std::to_string(stride),
        "must be a positive multiple of the cell size (" + std::to_string(hog.cell_size) + ")");
  if (min_object_height < 0) Bad("min_object_height", std::to_string(min_object_height), "must be >= 0");
  if (min_object_height > 0 && hog.window_height > 16 * min_object_height)
    Bad("min_object_height", std::to_string(min_object_height),
        "must be at least 1/16 of the window height (" + std::to_string(hog.window_height) + ")");
  if (max_object_height < 0) Bad("max_object_height", std::to_string(max_object_height), "must be >= 0");
  if (max_object_height > 0 && min_object_height > max_object_height)
    Bad("min_object_height", std::to_string(min_object_height), "exceeds max_object_height");
  if (!(first_scale >= 0.05 && first_scale <= 16))
    Bad("first_scale", std::to_string(first_scale), "must be in [0.05, 16]");
  if (min_object_height > 0 && first_scale != 1.0)
    Bad("first_scale", std::to_string(first_scale), "goes without min_object_height (give one)");
  if (max_levels < 1) Bad("max_levels", std::to_string(max_levels), "must be >= 1");
  if (pad_px < 0 || pad_px > 512) Bad("pad_px", std::to_string(pad_px), "must be in [0, 512]");
  if (approximate_levels < 0 || approximate_levels > 16)
    Bad("approximate_levels", std::to_string(approximate_levels), "must be in [0, 16] (0: exact)");
  if (min_score && std::isnan(*min_score)) Bad("min_score", "nan", "must be a number");
  if (max_candidates < 0) Bad("max_candidates", std::to_string(max_candidates), "must be >= 0 (0: all)");
  if (!(box_height_fraction > 0 && box_height_fraction <= 1))
    Bad("box_height_fraction", std::to_string(box_height_fraction), "must be in (0, 1]");
  if (!(box_aspect > 0 && box_aspect <= 4))
    Bad("box_aspect", std::to_string(box_aspect), "must be in (0, 4]");
  if (threads < 1) Bad("threads", std::to_string(threads), "must be >= 1");
  nms.Validate();
}

hog::PyramidOptions DetectorOptions::Pyramid(const hog::HogOptions& hog) const {
  hog::PyramidOptions p;
  p.scale_step = scale_step;
  // A level of factor s shows objects of height window_height / s.
  p.first_scale = min_object_height > 0 ? double(hog.window_height) / min_object_height : first_scale;
  p.max_levels = max_levels;
  p.max_object_height = max_object_height;
  p.interpolation = interpolation;
  p.approximate_levels = hog::CanApproximateLevels(hog) && !mirror_average ? approximate_levels : 0;
  return p;
}

void DetectionStats::Add(const DetectionStats& o) {
  levels += o.levels;
  windows += o.windows;
  accepted += o.accepted;
  if (rejected_at.size() < o.rejected_at.size()) rejected_at.resize(o.rejected_at.size(), 0);
  for (size_t i = 0; i < o.rejected_at.size(); ++i) rejected_at[i] += o.rejected_at[i];
  hog_seconds += o.hog_seconds;
  evaluate_seconds += o.evaluate_seconds;
  nms_seconds += o.nms_seconds;
}

PedestrianDetector::PedestrianDetector(std::shared_ptr<const scoring::WindowScorer> scorer,
                                       DetectorOptions options)
    : scorer_(std::move(scorer)),
      options_(options),
      hog_(scorer_ ? scorer_->Hog() : hog::HogOptions{}) {
  if (!scorer_) throw std::invalid_argument("PedestrianDetector: no scorer");
  options_.Validate(scorer_->Hog());
  pyramid_ = options_.Pyramid(scorer_->Hog());
  pyramid_.Validate();
  min_score_ = options_.min_score ? *options_.min_score : scorer_->DefaultMinScore();
  // A floor of the options' own, or a model's operating point above its decision threshold.
  score_floor_ = options_.min_score.has_value() || min_score_ > scorer_->DecisionThreshold();
}

std::vector<double> PedestrianDetector::Scales(cv::Size image) const {
  const int p = 2 * options_.pad_px;
  return hog::PyramidScales({image.width + p, image.height + p}, scorer_->Hog(), pyramid_);
}

std::vector<Detection> PedestrianDetector::Detect(const cv::Mat& image, DetectionStats* stats) const {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("PedestrianDetector::Detect: image must be 8-bit, 1 or 3 channels");
  const int pad = options_.pad_px;
  if (pad == 0) return DetectUnpadded(image, stats);
  cv::Mat padded;
  cv::copyMakeBorder(image, padded, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  std::vector<Detection> found = DetectUnpadded(padded, stats);
  // NMS commutes with the shift; clipping comes after it, so that two boxes clipped
  // alike at the edge do not suppress each other more than they did unclipped.
  const cv::Rect2d frame(0, 0, image.cols, image.rows);
  std::vector<Detection> out;
  out.reserve(found.size());
  for (Detection& d : found) {
    d.box.x -= pad;
    d.box.y -= pad;
    d.window.x -= pad;
    d.window.y -= pad;
    d.box &= frame;
    if (d.box.width > 0 && d.box.height > 0) out.push_back(d);
  }
  return out;
}

std::vector<Detection> PedestrianDetector::DetectUnpadded(const cv::Mat& image,
                                                          DetectionStats* stats) const {
  // The frame split into channel planes once (kLinear), read by every level (and thread).
  const hog::ImagePyramid pyramid(image, hog_, pyramid_);
  const std::vector<double>& scales = pyramid.scales();
  std::vector<LevelResult> results(scales.size());
  const auto& h = scorer_->Hog();
  const int step = options_.stride / h.cell_size;
  const cascade::CascadeEvaluator* cascade = scorer_->Cascade();
  const int stages = cascade ? cascade->num_stages() : 0;
  const float threshold = scorer_->DecisionThreshold();
  const bool person_box = options_.box == BoxConvention::kPersonInWindow;
  const bool verifies = cascade && scorer_->Verifies();
  // The frame's colours for a verifying scorer, built once and read by every level.
  std::optional<hog::WindowColour> colour;
  if (verifies) colour.emplace(image);

  auto run_level = [&](size_t i, Scratch& scratch) {
    const bool timed = options_.measure_phases;
    const double t0 = timed ? ThreadSeconds() : 0.0;
    const double s = scales[i];
    const cv::Size size = pyramid.level_size(int(i));
    pyramid.ComputeLevel(int(i), &scratch.grid, &scratch.pyramid);
    const hog::HogGrid& grid = scratch.grid;
    const bool mirrored = options_.mirror_average;
    if (mirrored) pyramid.ComputeMirroredLevel(int(i), &scratch.mirror, &scratch.mirror_image);
    const double sx = double(image.cols) / size.width, sy = double(image.rows) / size.height;
    // Window (cx, cy) of this level in the image, each axis by its own level ratio (the
    // level's rounded size; HogGrid::WindowInSource divides by the nominal scale instead).
    const auto window_of = [&](int cx, int cy) {
      return cv::Rect2d(cx * h.cell_size * sx, cy * h.cell_size * sy, h.window_width * sx, h.window_height * sy);
    };
    LevelResult& out = results[i];
    out.detections.clear();
    out.stats = {};
    out.stats.rejected_at.assign(stages, 0);
    const double t1 = timed ? ThreadSeconds() : 0.0;
    auto emit = [&](int cx, int cy, float score, int stages_passed) {
      Detection d;
      d.window = window_of(cx, cy);
      if (person_box) {
        // The window's centre in the original image, the person's box about it.
        const double bh = h.window_height * options_.box_height_fraction / s;
        const double bw = bh * options_.box_aspect;
        const double x = (grid.origin().x + cx * h.cell_size) / s;
        const double y = (grid.origin().y + cy * h.cell_size) / s;
        const double cxw = x + h.window_width / (2 * s), cyw = y + h.window_height / (2 * s);
        d.box = cv::Rect2d(cxw - bw / 2, cyw - bh / 2, bw, bh);
      } else {
        d.box = d.window;
      }
      d.score = score;
      d.scale = s;
      d.stages_passed = stages_passed;
      out.detections.push_back(d);
    };
    if (cascade) {
      // Windows are evaluated in batches of whole rows (cascade::CascadeEvaluator::
      // EvaluateMany: stage by stage over the batch, vectorised gathers) and read back in
      // row-major order, so detections come out in the same order as window by window.
      auto& cells = scratch.cells;
      auto& res = scratch.results;
      for (int cy0 = 0; cy0 < grid.windows_y();) {
        cells.clear();
        for (; cy0 < grid.windows_y() && cells.size() < kBatchWindows; cy0 += step)
          for (int cx = 0; cx < grid.windows_x(); cx += step) cells.emplace_back(cx, cy0);
        res.resize(cells.size());
        cascade->EvaluateMany(grid, cells, res.data());
        if (mirrored) {
          // Window (cx, cy) is the mirror's (windows_x - 1 - cx, cy): the mean score, accepted
          // by both (rejected at the earlier of the two stages where not).
          auto& mc = scratch.mirror_cells;
          auto& mr = scratch.mirror_results;
          mc.clear();
          for (const cv::Point& c : cells) mc.emplace_back(grid.windows_x() - 1 - c.x, c.y);
          mr.resize(mc.size());
          cascade->EvaluateMany(scratch.mirror, mc, mr.data());
          for (size_t j = 0; j < cells.size(); ++j) {
            const bool both = res[j].accepted && mr[j].accepted;
            res[j].score = 0.5f * (res[j].score + mr[j].score);
            res[j].stages_passed = std::min(res[j].stages_passed, mr[j].stages_passed);
            res[j].accepted = both;
          }
        }
        if (verifies) {
          // The accepted windows that can still reach the floor get their final scores
          // (the level's grid for their HOG, the frame's colours), before the floor.
          auto& vc = scratch.verify_cells;
          auto& vw = scratch.verify_windows;
          auto& vs = scratch.verify_scores;
          auto& vi = scratch.verify_index;
          vc.clear();
          vw.clear();
          vs.clear();
          vi.clear();
          for (size_t j = 0; j < cells.size(); ++j) {
            if (!res[j].accepted) continue;
            if (score_floor_ && scorer_->MaxVerifiedScore(res[j].score) < min_score_) continue;
            vc.push_back(cells[j]);
            vw.push_back(window_of(cells[j].x, cells[j].y));
            vs.push_back(res[j].score);
            vi.push_back(j);
          }
          scorer_->Verify(grid, vc, *colour, vw, vs);
          for (size_t k = 0; k < vi.size(); ++k) res[vi[k]].score = vs[k];
        }
        for (size_t j = 0; j < cells.size(); ++j) {
          const cascade::WindowResult& r = res[j];
          ++out.stats.windows;
          if (r.accepted) ++out.stats.accepted;
          else ++out.stats.rejected_at[r.stages_passed];
          // Without a floor of its own the cascade's decision counts (the score of a
          // window rejected at the last stage may round up to the threshold in float).
          const bool keep = score_floor_ ? r.score >= min_score_ : r.accepted;
          if (keep) emit(cells[j].x, cells[j].y, r.score, r.stages_passed);
        }
      }
    } else {
      scorer_->ScoreWindows(grid, &scratch.scores);
      if (mirrored) scorer_->ScoreWindows(scratch.mirror, &scratch.mirror_scores);
      for (int cy = 0; cy < grid.windows_y(); cy += step)
        for (int cx = 0; cx < grid.windows_x(); cx += step) {
          const size_t row = size_t(cy) * grid.windows_x();
          float v = scratch.scores[row + cx];
          if (mirrored) v = 0.5f * (v + scratch.mirror_scores[row + grid.windows_x() - 1 - cx]);
          ++out.stats.windows;
          if (v >= threshold) ++out.stats.accepted;
          if (v >= min_score_) emit(cx, cy, v, 0);
        }
    }
    if (timed) {
      out.stats.hog_seconds = t1 - t0;
      out.stats.evaluate_seconds = ThreadSeconds() - t1;
    }
  };

  // Scratch buffers are per thread (the caller's, or TBB's workers'), kept from frame to
  // frame: a worker runs one level at a time, so no two levels share them.
  thread_local Scratch scratch;
  if (options_.threads == 1) {
    for (size_t i = 0; i < scales.size(); ++i) run_level(i, scratch);
  } else {
    tbb::task_arena arena(options_.threads);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, scales.size(), 1),
                        [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i) run_level(i, scratch);
                        });
    });
  }

  std::vector<Detection> all;
  DetectionStats total;
  total.rejected_at.assign(stages, 0);
  for (const auto& r : results) {
    all.insert(all.end(), r.detections.begin(), r.detections.end());
    total.Add(r.stats);
  }
  total.levels = int(scales.size());
  const double t_nms = options_.measure_phases ? ThreadSeconds() : 0.0;
  if (options_.max_candidates > 0 && int(all.size()) > options_.max_candidates) {
    std::nth_element(all.begin(), all.begin() + options_.max_candidates, all.end(),
                     [](const Detection& a, const Detection& b) { return a.score > b.score; });
    all.resize(size_t(options_.max_candidates));
  }
  std::vector<Detection> kept = SuppressNonMaxima(std::move(all), options_.nms);
  if (options_.measure_phases) total.nms_seconds = ThreadSeconds() - t_nms;
  if (stats) *stats = total;
  return kept;
}

}  // namespace lookout::vision
