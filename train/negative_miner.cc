#include "train/negative_miner.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cascade/cascade_evaluator.h"
#include "hogcore/hog_extractor.h"
#include "hogcore/image_pyramid.h"

namespace lookout::train {
namespace {

constexpr int kBatch = 32;           // sources per batch: fixed, so results never depend on threads
constexpr double kOversample = 4.0;  // expected accepted windows kept per pass / wanted

}  // namespace

NegativeMiner::NegativeMiner(const std::vector<cv::Mat>& images, const TrainOptions& o)
    : images_(images), options_(o) {
  // The one pyramid (hogcore/image_pyramid.h) from step^up, the largest power of the step
  // <= neg_scale_max, down by the step: the factors step^j for integer j, so scale 1 (the
  // images as they are, unresampled like the positives and like run-time frames) is always
  // a level; resampled levels alone would let the cascade learn "smoothed means
  // background". (Any factor the options allow: the ladder is not validated against the
  // detector's ranges.)
  int up = 0;
  while (std::pow(o.neg_scale_step, up + 1) <= o.neg_scale_max * (1 + 1e-9)) ++up;
  hog::PyramidOptions pyramid;
  pyramid.scale_step = o.neg_scale_step;
  pyramid.first_scale = std::pow(o.neg_scale_step, up);
  pyramid.max_levels = up + 64;
  pyramid.interpolation = hog::PyramidInterpolation::kLinear;
  for (int i = 0; i < static_cast<int>(images.size()); ++i) {
    const cv::Size sz = images[i].size();
    for (int m = 0; m < (o.mirror_negatives ? 2 : 1); ++m) {
      for (double s : hog::PyramidScales(sz, o.hog, pyramid)) {
        const cv::Size level = hog::PyramidLevelSize(sz, s);
        const int64_t n = hog::CountLevelWindows(level, o.hog);
        if (n > 0) {
          sources_.push_back({i, m == 1, s, level, n});
          total_windows_ += n;
        }
      }
    }
  }
}

MiningResult NegativeMiner::Mine(const cascade::ClassicalCascade& cascade, int stage, int wanted,
                                 double expected_acceptance,
                                 const ProgressCallback& progress) const {
  const double expected = std::max(expected_acceptance, 1e-12) * double(total_windows_);
  const double p = std::min(1.0, kOversample * wanted / expected);
  MiningResult r = Pass(cascade, stage, wanted, p, progress);
  if (r.count < wanted && p < 1.0) {
    // The estimate was too low: every accepted window is needed, so scan again keeping all.
    MiningResult again = Pass(cascade, stage, wanted, 1.0, progress);
    again.windows_scanned += r.windows_scanned;
    again.windows_accepted += r.windows_accepted;
    return again;
  }
  return r;
}

MiningResult NegativeMiner::Pass(const cascade::ClassicalCascade& cascade, int stage, int wanted,
                                 double p, const ProgressCallback& progress) const {
  const hog::HogOptions& ho = options_.hog;
  const int D = ho.DescriptorSize();
  const hog::HogExtractor extractor(ho);
  const cascade::CascadeEvaluator eval(cascade);

  // Visiting order: a Fisher-Yates shuffle seeded by (seed, stage).
  std::vector<uint32_t> order(sources_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<uint32_t>(i);
  uint64_t st = options_.seed * 0x2545F4914F6CDD1Dull + uint64_t(stage) * 0x9E3779B97F4A7C15ull;
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[SplitMix64(&st) % i]);

  struct Slot {
    std::vector<float> desc;
    int count = 0;
    int64_t scanned = 0, accepted = 0;
  };
  struct Scratch {
    cv::Mat flipped, scaled;
    hog::HogGrid grid;
    std::vector<float> d;
  };
  tbb::enumerable_thread_specific<Scratch> scratch;
  const uint64_t p_bits = p >= 1.0 ? ~0ull : static_cast<uint64_t>(std::ldexp(p, 64));

  MiningResult r;
  std::vector<Slot> slots(kBatch);
  const std::string what = "stage " + std::to_string(stage + 1) + ": mining negatives";
  for (size_t b0 = 0; b0 < order.size() && r.count < wanted; b0 += kBatch) {
    const size_t b1 = std::min(order.size(), b0 + kBatch);
    // No slot needs more than the batch's remaining request (bounds memory at p = 1).
    const int remaining = wanted - r.count;
    tbb::parallel_for(b0, b1, [&](size_t k) {
      const Source& src = sources_[order[k]];
      Slot& slot = slots[k - b0];
      slot = Slot{};
      Scratch& s = scratch.local();
      const cv::Mat* img = &images_[src.image];
      if (src.mirror) {
        cv::flip(*img, s.flipped, 1);
        img = &s.flipped;
      }
      if (src.size != img->size()) {
        const bool area = options_.neg_area_shrink && src.scale < 1.0;
        cv::resize(*img, s.scaled, src.size, 0, 0, area ? cv::INTER_AREA : cv::INTER_LINEAR);
        img = &s.scaled;
      }
      extractor.Compute(*img, &s.grid);
      uint64_t rng = (options_.seed ^ 0xD1B54A32D192ED03ull) + uint64_t(stage) * 0xA24BAED4963EE407ull +
                     uint64_t(order[k]) * 0x9FB21C651E98DF25ull;
      const int wx = s.grid.windows_x(), wy = s.grid.windows_y();
      s.d.resize(D);
      for (int cy = 0; cy < wy; ++cy)
        for (int cx = 0; cx < wx; ++cx) {
          ++slot.scanned;
          if (!eval.Evaluate(s.grid, cx, cy).accepted) continue;
          ++slot.accepted;
          if (p_bits != ~0ull && SplitMix64(&rng) >= p_bits) continue;
          if (slot.count >= remaining) continue;
          s.grid.WindowDescriptor(cx, cy, s.d.data());
          slot.desc.insert(slot.desc.end(), s.d.begin(), s.d.end());
          ++slot.count;
        }
    });
    for (size_t k = b0; k < b1; ++k) {
      Slot& slot = slots[k - b0];
      r.windows_scanned += slot.scanned;
      r.windows_accepted += slot.accepted;
      ++r.sources_scanned;
      const int take = std::min(slot.count, wanted - r.count);
      r.descriptors.insert(r.descriptors.end(), slot.desc.begin(), slot.desc.begin() + size_t(take) * D);
      r.count += take;
      std::vector<float>().swap(slot.desc);
    }
    if (progress) progress({what, static_cast<int64_t>(b1), static_cast<int64_t>(order.size())});
  }
  r.full_pass = r.sources_scanned == static_cast<int64_t>(order.size());
  if (progress) progress({what, static_cast<int64_t>(order.size()), static_cast<int64_t>(order.size())});
  return r;
}

}  // namespace lookout::train
