// TrainOptions: everything that decides what `lookout train` learns (SPEC §4, 3.2.2),
// with the paper's defaults (28 stages, d = 0.999, f = 0.5, 64x128 window).
// Validate() names the bad field; Canonical() is the text that is hashed for --resume and
// stored in the model's provenance (it leaves out what cannot change the model: threads,
// output folder, progress).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "hogcore/hog_options.h"

namespace lookout::train {

struct TrainOptions {
  // Data. Positives: crops holding the detection window at their centre (INRIA H96:
  // 96x160 crops, window at (16, 16)). Negatives: images without people.
  std::filesystem::path pos_list, pos_root;
  std::filesystem::path neg_list, neg_root;
  bool mirror_positives = false;   // add left-right mirrors (INRIA lists already hold them)
  // > 0: also the windows shifted by this many pixels left, right, up and down in each crop
  // (beyond the paper; INRIA's crops leave 16 px around the window). 0: the centred one.
  int positive_jitter_px = 0;
  int num_positives = 0;           // use the first N positives of the list (0: all)
  int min_positives = 100;         // refuse to train on fewer readable positives

  hog::HogOptions hog;             // 64x128 window by default

  int num_stages = 28;             // paper: 28
  double min_hit_rate = 0.999;     // d, per stage, on the stage's positives
  double max_false_alarm = 0.5;    // f, per stage, on the stage's negatives
  int max_weak_per_stage = 200;    // a stage that reaches it stops short of f (reported)
  // Weak classifiers: 1 = the paper's stumps; 2 = depth-2 trees (beyond the paper,
  // docs/TRAINING.md). max_weak_per_stage counts trees.
  int tree_depth = 1;
  // > 0: when the negatives run out (fewer than num_negatives, at least
  // final_stage_min_negatives), one final stage is boosted on those left, with up to this
  // many weak classifiers or until its false alarm is <= final_stage_false_alarm, and
  // training ends there (beyond the paper: a strong last stage, as soft cascades end).
  // 0: training ends at the exhausted stage (the paper's).
  int final_stage_weak = 0;
  double final_stage_false_alarm = 0.01;
  int final_stage_min_negatives = 500;
  int num_negatives = 4000;        // negatives per stage (bootstrapped windows)
  // > 0 (beyond the paper): up to this share of each stage's negatives are windows on a
  // part of a person, bootstrapped like the others from images cut out of the positive
  // crops (the upper and the lower kPartNegativeFraction of the person with the crop's
  // margin: PartNegativeImages, train/training_data.h) and scanned at the negative scales. No window of a cut
  // holds the whole person (its person box has IoU < 0.5 with the person's), so they are
  // true negatives: the windows on a head and torso, or on legs, of a person larger than
  // the window, which a detector trained on person-free photographs never saw. 0: off.
  double part_negative_share = 0.0;

  // Negative windows: every cell-aligned position of every pyramid level of every image and
  // of its mirror. Levels scale the image by step^j for integer j, from the largest
  // <= neg_scale_max down to the smallest size that holds a window; scale 1 is always one
  // (scales above 1 upsample).
  bool mirror_negatives = true;
  double neg_scale_max = 4.0;
  double neg_scale_step = 1.25;
  // How a negative image is shrunk to a level below scale 1: false, INTER_LINEAR (the
  // paper's, and the detector's fused default); true, INTER_AREA, as `lookout eval`'s
  // pyramid and the window-level protocol form those levels (beyond the paper). Levels
  // above 1 are INTER_LINEAR either way.
  bool neg_area_shrink = false;
  // Stop when the cascade so far accepts fewer than this share of the scanned negative
  // windows (0: only stop when the images cannot supply num_negatives windows).
  double min_acceptance_ratio = 0.0;

  uint64_t seed = 1;

  // Run-time only (not hashed).
  int threads = 0;                 // 0: all cores
  std::filesystem::path output_dir;
  int checkpoint_pause_ms = 0;     // sleep after each checkpoint (to test interruption)

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
  // "stages=28 d=0.999 f=0.5 ..." (exact values; HOG options included).
  std::string Canonical() const;
};

}  // namespace lookout::train
