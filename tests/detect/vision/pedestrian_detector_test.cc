#include "detect/vision/pedestrian_detector.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace lookout::vision {
namespace {

cv::Mat Scene(uint32_t seed) {
  cv::Mat img(300, 400, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, {0, 0}, 3);
  for (int i = 0; i < 6; ++i)  // some upright structures
    cv::rectangle(img, cv::Rect(rng.uniform(0, 350), rng.uniform(0, 150), 20, 140),
                  cv::Scalar::all(rng.uniform(0, 255)), cv::FILLED);
  return img;
}

// A one-stage cascade on one feature: accepts windows whose feature f exceeds the
// median over the scene's windows at scale 1, so that about half of them pass.
cascade::ClassicalCascade MedianCascade(const cv::Mat& scene, int feature) {
  const hog::HogExtractor hog;
  const hog::HogGrid g = hog.Compute(scene);
  std::vector<float> v;
  for (int cy = 0; cy < g.windows_y(); ++cy)
    for (int cx = 0; cx < g.windows_x(); ++cx) v.push_back(g.WindowDescriptor(cx, cy)[feature]);
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  const cascade::Stump s{feature, v[v.size() / 2], -1.f, 1.f};
  return cascade::ClassicalCascade(hog::HogOptions{}, {cascade::Stage({s}, 0.f)});
}

TEST(PedestrianDetectorTest, ScalesFollowTheStepUntilTheWindowNoLongerFits) {
  const cv::Mat scene = Scene(1);
  const PedestrianDetector det(cascade::CascadeEvaluator(MedianCascade(scene, 100)), {});
  const auto s = det.Scales({572, 434});
  ASSERT_FALSE(s.empty());
  EXPECT_DOUBLE_EQ(s.front(), 1.0);
  EXPECT_GE(434 * s.back(), 127.5);
  EXPECT_LT(434 * s.back() / 1.05, 127.5);
  EXPECT_EQ(s.size(), size_t(std::floor(std::log(434.0 / 128) / std::log(1.05))) + 1);
  DetectorOptions o;
  o.min_object_height = 64;  // people half the window height: upsample twice first
  o.max_object_height = 200;
  const PedestrianDetector up(cascade::CascadeEvaluator(MedianCascade(scene, 100)), o);
  const auto su = up.Scales({572, 434});
  EXPECT_DOUBLE_EQ(su.front(), 2.0);
  EXPECT_GE(su.back() * 200, 128 * 0.999);
}

TEST(PedestrianDetectorTest, FindsExactlyTheWindowsTheCascadeAccepts) {
  const cv::Mat scene = Scene(2);
  const auto cascade = MedianCascade(scene, 1234);
  DetectorOptions o;
  o.nms.method = NmsMethod::kNone;
  o.scale_step = 1.3;
  const PedestrianDetector det(cascade::CascadeEvaluator(cascade), o);
  DetectionStats stats;
  const auto dets = det.Detect(scene, &stats);
  // Brute force: every window of every level, descriptor by descriptor.
  const hog::HogExtractor hog;
  std::vector<cv::Rect2d> expected;
  int64_t windows = 0;
  for (double s : det.Scales(scene.size())) {
    cv::Mat level = scene;
    const cv::Size size(int(std::lround(scene.cols * s)), int(std::lround(scene.rows * s)));
    if (size != scene.size()) cv::resize(scene, level, size, 0, 0, cv::INTER_LINEAR);
    const auto g = hog.Compute(level);
    const double sx = double(scene.cols) / size.width, sy = double(scene.rows) / size.height;
    for (int cy = 0; cy < g.windows_y(); ++cy)
      for (int cx = 0; cx < g.windows_x(); ++cx, ++windows)
        if (cascade.Accepts(g.WindowDescriptor(cx, cy).data()))
          expected.emplace_back(cx * 8 * sx, cy * 8 * sy, 64 * sx, 128 * sy);
  }
  EXPECT_EQ(stats.windows, windows);
  EXPECT_EQ(stats.accepted, int64_t(expected.size()));
  ASSERT_EQ(dets.size(), expected.size());
  ASSERT_GT(expected.size(), 10u);
  ASSERT_LT(expected.size(), size_t(windows));
  std::vector<cv::Rect2d> got;
  for (const auto& d : dets) got.push_back(d.box);
  auto key = [](const cv::Rect2d& a, const cv::Rect2d& b) {
    return std::tie(a.width, a.y, a.x) < std::tie(b.width, b.y, b.x);
  };
  std::sort(got.begin(), got.end(), key);
  std::sort(expected.begin(), expected.end(), key);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i].x, expected[i].x, 1e-9);
    EXPECT_NEAR(got[i].y, expected[i].y, 1e-9);
    EXPECT_NEAR(got[i].height, expected[i].height, 1e-9);
  }
}

TEST(PedestrianDetectorTest, DetectionsDoNotDependOnThreadsOrRepetition) {
  const cv::Mat scene = Scene(3);
  const auto cascade = MedianCascade(scene, 2000);
  DetectorOptions one, two;
  two.threads = 2;
  const PedestrianDetector a(cascade::CascadeEvaluator(cascade), one);
  const PedestrianDetector b(cascade::CascadeEvaluator(cascade), two);
  const auto da = a.Detect(scene), db = b.Detect(scene), da2 = a.Detect(scene);
  ASSERT_FALSE(da.empty());
  ASSERT_EQ(da.size(), db.size());
  ASSERT_EQ(da.size(), da2.size());
  for (size_t i = 0; i < da.size(); ++i) {
    EXPECT_EQ(da[i].box, db[i].box);
    EXPECT_EQ(da[i].score, db[i].score);
    EXPECT_EQ(da[i].box, da2[i].box);
  }
}

TEST(PedestrianDetectorTest, ValidatesOptionsAndInput) {
  const cv::Mat scene = Scene(4);
  const auto cascade = MedianCascade(scene, 10);
  DetectorOptions o;
  o.stride = 12;
  EXPECT_THROW(PedestrianDetector(cascade::CascadeEvaluator(cascade), o), std::invalid_argument);
  o = {};
  o.scale_step = 1.0;
  EXPECT_THROW(PedestrianDetector(cascade::CascadeEvaluator(cascade), o), std::invalid_argument);
  const PedestrianDetector det(cascade::CascadeEvaluator(cascade), {});
  EXPECT_THROW(det.Detect(cv::Mat()), std::invalid_argument);
  EXPECT_TRUE(det.Detect(cv::Mat(100, 50, CV_8UC3, cv::Scalar::all(0))).empty());
}

}  // namespace
}  // namespace lookout::vision
