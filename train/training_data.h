// TrainingData: the checked, decoded training set. Positives are turned into window
// descriptors once (the window centred in each crop, plus mirrors on request); negative
// images are kept decoded for mining. Unreadable or too-small files are skipped and listed
// (file and reason); too few positives is refused with the reason. The content hash covers
// every used file's bytes and list position, so --resume notices changed data.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "common/progress.h"
#include "train/train_options.h"

namespace lookout::train {

struct SkippedFile {
  std::string path;
  std::string reason;
};

struct TrainingData {
  int descriptor_size = 0;
  int num_positives = 0;                 // rows of `positives`
  std::vector<float> positives;          // num_positives x descriptor_size, row-major
  std::vector<cv::Mat> negative_images;  // CV_8UC1 or CV_8UC3
  // With options.part_negative_share > 0: PartNegativeImages of every usable positive
  // crop (not of the mirrors: the miner mirrors), in list order; else empty.
  std::vector<cv::Mat> part_images;
  std::vector<SkippedFile> skipped;      // unreadable / unusable files, in list order
  int positive_files = 0;                // readable positive files used
  uint64_t hash = 0;                     // FNV-1a over list positions and file bytes
  std::string Describe(const TrainOptions& options) const;  // for the provenance
};

// Positive windows of a list of crops (the window centred in each crop, plus mirrors):
// decoded and described in parallel, in list order; unusable files skipped and listed.
struct PositiveWindows {
  int descriptor_size = 0;
  int count = 0;                    // rows of `descriptors`
  std::vector<float> descriptors;   // count x descriptor_size, row-major
  int files = 0;                    // usable files
  std::vector<SkippedFile> skipped;
  uint64_t hash = 0;                // FNV-1a over the files' bytes, in list order
  std::vector<cv::Mat> part_images; // with want_parts: PartNegativeImages of each usable file
};
// Uses the first `max_files` entries of the list (0: all). Throws when the list cannot be read.
// jitter_px > 0 (beyond the paper): also the windows shifted by jitter_px left, right, up
// and down from the centred one, where they fit in the crop (and so for the mirror); rows
// per file: centred, then the shifts, then the mirror's.
PositiveWindows LoadPositiveWindows(const std::filesystem::path& list,
                                    const std::filesystem::path& root, const hog::HogOptions& hog,
                                    bool mirror, int max_files = 0,
                                    const ProgressCallback& progress = {}, int jitter_px = 0,
                                    bool want_parts = false);

// The share of the person's height each part cut keeps (see PartNegativeImages).
inline constexpr double kPartNegativeFraction = 0.7;

// The two part-of-person images of a positive crop (beyond the paper, --part-negatives):
// the crop's full width, from its top down to kPartNegativeFraction of the person's height
// (head and torso), and from (1 - kPartNegativeFraction) of it down to the crop's bottom
// (legs). The person is the window's middle 0.75 of its height (INRIA H96), the window
// centred (PositiveWindowCorner). Each cut is shorter than the window, so the miner only
// scans it upsampled, where every window holds a part of the person: its person box (the
// window's middle 0.75, 0.41 of that wide) has an IoU below 0.5 with the person's (so
// wide too; TrainingDataTest checks every window at every scale up to 4).
std::vector<cv::Mat> PartNegativeImages(const cv::Mat& crop, const hog::HogOptions& hog);

// Reads and checks the lists of `options` (in parallel, deterministic). Throws
// std::runtime_error when a list cannot be read, when fewer than options.min_positives
// positives are usable, or when no negative image is usable; the message says why and
// lists the first skipped files.
TrainingData LoadTrainingData(const TrainOptions& options, const ProgressCallback& progress = {});

// The window of a positive crop: centred (INRIA H96: (16, 16) in a 96x160 crop).
// Requires the crop to be at least the window's size.
cv::Point PositiveWindowCorner(cv::Size crop, const hog::HogOptions& hog);

uint64_t Fnv1a(const void* data, size_t size, uint64_t h = 1469598103934665603ull);

}  // namespace lookout::train
