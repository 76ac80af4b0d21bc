#include "tests/train/synthetic_data.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>
#include <random>

namespace lookout::train::testing {

SyntheticSet WriteSyntheticSet(const std::filesystem::path& dir, int positives, int negatives,
                               uint32_t seed) {
  std::filesystem::create_directories(dir / "pos");
  std::filesystem::create_directories(dir / "neg");
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> shift(-3, 3), grey(90, 170), dark(20, 60);
  SyntheticSet set{dir / "pos.lst", dir / "neg.lst"};
  std::ofstream pl(set.pos_list), nl(set.neg_list);
  cv::RNG cvrng(seed);
  for (int i = 0; i < positives; ++i) {
    cv::Mat img(128, 64, CV_8UC1, cv::Scalar(grey(rng)));
    cv::Mat noise(img.size(), CV_8UC1);
    cvrng.fill(noise, cv::RNG::NORMAL, 0, 20);
    // A faint to clear body (contrast 30..70 grey levels) under noise.
    const int dx = shift(rng), dy = shift(rng);
    const int v = static_cast<int>(img.at<uchar>(0, 0)) - std::uniform_int_distribution<int>(30, 70)(rng);
    cv::ellipse(img, {32 + dx, 22 + dy}, {9, 11}, 0, 0, 360, cv::Scalar(v), cv::FILLED);
    cv::rectangle(img, cv::Rect(20 + dx, 34 + dy, 24, 46), cv::Scalar(v), cv::FILLED);
    cv::rectangle(img, cv::Rect(22 + dx, 80 + dy, 8, 40), cv::Scalar(v), cv::FILLED);
    cv::rectangle(img, cv::Rect(34 + dx, 80 + dy, 8, 40), cv::Scalar(v), cv::FILLED);
    img += noise;
    const std::string name = "pos/p" + std::to_string(i) + ".png";
    cv::imwrite((dir / name).string(), img);
    pl << name << "\n";
  }
  for (int i = 0; i < negatives; ++i) {
    cv::Mat img(160, 160, CV_8UC1, cv::Scalar(grey(rng)));
    // Clutter that shares parts of a body's look: dark bars, blobs and boxes of any
    // orientation and size, so that several stages are needed to reject it.
    std::uniform_int_distribution<int> pos(0, 150), len(6, 60), thick(4, 26);
    for (int k = 0; k < 7; ++k) {
      const int x = pos(rng), y = pos(rng), kind = k % 3;
      const cv::Scalar v(dark(rng) + 20 * (k % 2));
      if (kind == 0) cv::rectangle(img, cv::Rect(x, y, thick(rng), len(rng)), v, cv::FILLED);
      if (kind == 1) cv::rectangle(img, cv::Rect(x, y, len(rng), thick(rng)), v, cv::FILLED);
      if (kind == 2) cv::ellipse(img, {x, y}, {thick(rng) / 2 + 3, thick(rng) / 2 + 3}, 0, 0, 360, v, cv::FILLED);
    }
    cv::Mat noise(img.size(), CV_8UC1);
    cvrng.fill(noise, cv::RNG::NORMAL, 0, 20);
    img += noise;
    const std::string name = "neg/n" + std::to_string(i) + ".png";
    cv::imwrite((dir / name).string(), img);
    nl << name << "\n";
  }
  return set;
}

TrainOptions FastOptions(const SyntheticSet& set, const std::filesystem::path& out) {
  TrainOptions o;
  o.pos_list = set.pos_list;
  o.pos_root = set.pos_list.parent_path();
  o.neg_list = set.neg_list;
  o.neg_root = set.neg_list.parent_path();
  o.min_positives = 20;
  o.num_stages = 3;
  o.max_weak_per_stage = 8;
  o.num_negatives = 100;
  o.neg_scale_max = 1.5;
  o.neg_scale_step = 1.25;
  o.output_dir = out;
  return o;
}

}  // namespace lookout::train::testing
