#include "detect/vision/pedestrian_detector.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <opencv2/videoio.hpp>

#include <filesystem>

#include "cascade/model_file.h"
#include "cascade/scoring/cascade_window_scorer.h"
#include "cascade/scoring/linear_window_scorer.h"
#include "hogcore/simd_target.h"
#include "tests/cascade/verifier_test_util.h"
#include "tests/test_support.h"

namespace lookout::vision {
namespace {

std::shared_ptr<const scoring::WindowScorer> Scorer(const cascade::ClassicalCascade& c) {
  return std::make_shared<scoring::CascadeWindowScorer>(c, "test");
}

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
  const PedestrianDetector det(Scorer(MedianCascade(scene, 100)), {});
  const auto s = det.Scales({572, 434});
  ASSERT_FALSE(s.empty());
  EXPECT_DOUBLE_EQ(s.front(), 1.0);
  EXPECT_GE(434 * s.back(), 127.5);
  EXPECT_LT(434 * s.back() / 1.05, 127.5);
  EXPECT_EQ(s.size(), size_t(std::floor(std::log(434.0 / 128) / std::log(1.05))) + 1);
  DetectorOptions o;
  o.min_object_height = 64;  // people half the window height: upsample twice first
  o.max_object_height = 200;
  const PedestrianDetector up(Scorer(MedianCascade(scene, 100)), o);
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
  o.approximate_levels = 0;  // every level from its pixels, as the brute force below
  const PedestrianDetector det(Scorer(cascade), o);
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
    EXPECT_NEAR(got[i].width, expected[i].width, 1e-9);
    EXPECT_NEAR(got[i].height, expected[i].height, 1e-9);
  }
}

TEST(PedestrianDetectorTest, DetectionsDoNotDependOnThreadsOrRepetition) {
  const cv::Mat scene = Scene(3);
  const auto cascade = MedianCascade(scene, 2000);
  DetectorOptions one, two;
  two.threads = 2;
  const PedestrianDetector a(Scorer(cascade), one);
  const PedestrianDetector b(Scorer(cascade), two);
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

// The approximated pyramid is the default where the scorer's HOG allows it; a HOG with
// OpenCV's voting (the opencv-default and dt-svm peers') is scanned exactly instead of
// refused, and an explicit 0 is exact for every HOG.
TEST(PedestrianDetectorTest, TheApproximatedDefaultScansAnUnapproximableHogExactly) {
  const DetectorOptions defaults;
  EXPECT_EQ(defaults.approximate_levels, 3);
  EXPECT_EQ(defaults.Pyramid(hog::HogOptions{}).approximate_levels, 3);
  hog::HogOptions compat;
  compat.spatial_interpolation = compat.gaussian_block_weight = true;
  EXPECT_NO_THROW(defaults.Validate(compat));
  EXPECT_EQ(defaults.Pyramid(compat).approximate_levels, 0);
  DetectorOptions exact;
  exact.approximate_levels = 0;
  EXPECT_EQ(exact.Pyramid(hog::HogOptions{}).approximate_levels, 0);
  DetectorOptions bad;
  bad.approximate_levels = 17;
  EXPECT_THROW(bad.Validate(hog::HogOptions{}), std::invalid_argument);
}

TEST(PedestrianDetectorTest, ValidatesOptionsAndInput) {
  const cv::Mat scene = Scene(4);
  const auto cascade = MedianCascade(scene, 10);
  DetectorOptions o;
  o.stride = 12;
  EXPECT_THROW(PedestrianDetector(Scorer(cascade), o), std::invalid_argument);
  o = {};
  o.scale_step = 1.0;
  EXPECT_THROW(PedestrianDetector(Scorer(cascade), o), std::invalid_argument);
  o = {};
  o.min_object_height = 100;
  o.first_scale = 1.5;  // two ways to give the first level
  EXPECT_THROW(PedestrianDetector(Scorer(cascade), o), std::invalid_argument);
  EXPECT_THROW(PedestrianDetector(nullptr, {}), std::invalid_argument);
  const PedestrianDetector det(Scorer(cascade), {});
  EXPECT_THROW(det.Detect(cv::Mat()), std::invalid_argument);
  EXPECT_TRUE(det.Detect(cv::Mat(100, 50, CV_8UC3, cv::Scalar::all(0))).empty());
}

// Scores below the cascade's threshold: a floor under it reports rejected windows too,
// with the same stage-ordered scores the scorer gives every window.
TEST(PedestrianDetectorTest, AScoreFloorBelowTheThresholdReportsRejectedWindowsWithTheirScores) {
  const cv::Mat scene = Scene(5);
  const auto scorer = Scorer(MedianCascade(scene, 321));
  DetectorOptions o;
  o.nms.method = NmsMethod::kNone;
  o.max_levels = 1;
  o.min_score = -1.f;
  DetectionStats stats;
  const auto all = PedestrianDetector(scorer, o).Detect(scene, &stats);
  std::vector<float> scores;
  scorer->ScoreWindows(hog::HogExtractor().Compute(scene), &scores);
  ASSERT_EQ(all.size(), scores.size());
  EXPECT_EQ(stats.windows, int64_t(scores.size()));
  ASSERT_EQ(stats.rejected_at.size(), 1u);
  EXPECT_EQ(stats.accepted + stats.rejected_at[0], stats.windows);
  std::vector<float> got;
  for (const auto& d : all) got.push_back(d.score);
  std::sort(got.begin(), got.end());
  std::sort(scores.begin(), scores.end());
  EXPECT_EQ(got, scores);
  // The cap keeps the best.
  o.max_candidates = 7;
  const auto best = PedestrianDetector(scorer, o).Detect(scene);
  ASSERT_EQ(best.size(), 7u);
  EXPECT_EQ(best.back().score, scores[scores.size() - 7]);
}

// mirror_average: each window's score is the mean of its own and its mirror's, the mirror
// read on the flipped frame's lattice. With a width that is no multiple of the cell (405),
// the flipped frame's lattice starts at 405 mod 8 = 5: the plain detector on the flipped
// frame without its first 5 columns has those windows on its own lattice, so the expected
// scores come from two plain scans (windows whose mirror touches that crop's left edge,
// where the crop changes the gradient, are left out). Every level is then exact.
TEST(PedestrianDetectorTest, MirrorAverageScoresAreTheMeanOfAWindowAndItsMirror) {
  cv::Mat scene = Scene(11);
  cv::copyMakeBorder(scene, scene, 0, 0, 0, 5, cv::BORDER_REFLECT);
  ASSERT_EQ(scene.cols, 405);
  const auto scorer = Scorer(MedianCascade(scene, 1234));
  DetectorOptions o;
  o.nms.method = NmsMethod::kNone;
  o.max_levels = 1;
  o.min_score = -1.f;
  cv::Mat flipped;
  cv::flip(scene, flipped, 1);
  const cv::Mat crop = flipped.colRange(5, 405).clone();
  auto by_corner = [&](const cv::Mat& img) {
    std::map<std::pair<int, int>, float> m;
    for (const Detection& d : PedestrianDetector(scorer, o).Detect(img))
      m[{int(std::lround(d.window.x)), int(std::lround(d.window.y))}] = d.score;
    return m;
  };
  const auto plain = by_corner(scene), mirror_plain = by_corner(crop);
  o.mirror_average = true;
  EXPECT_EQ(o.Pyramid(hog::HogOptions{}).approximate_levels, 0);
  const auto mean = by_corner(scene);
  ASSERT_EQ(mean.size(), plain.size());
  int checked = 0, differ = 0;
  for (const auto& [corner, score] : mean) {
    const int x = corner.first, y = corner.second;
    const int mx = 405 - x - 64 - 5;  // the mirror's corner in the crop
    if (mx == 0) continue;
    ASSERT_TRUE(plain.count(corner) && mirror_plain.count({mx, y})) << x << "," << y;
    EXPECT_EQ(score, 0.5f * (plain.at(corner) + mirror_plain.at({mx, y}))) << x << "," << y;
    differ += score != plain.at(corner);
    ++checked;
  }
  EXPECT_GT(checked, 500);
  EXPECT_GT(differ, checked / 4);  // the mirror changes many windows' scores
}

// A weighted model's operating point is the detector's default floor: only windows scoring
// at or above it are reported; an explicit min_score still overrides it; the paper score
// (another scale) ignores it.
TEST(PedestrianDetectorTest, AModelsOperatingPointIsTheDefaultFloor) {
  const cv::Mat scene = Scene(6);
  const cascade::WeightedCascade w(MedianCascade(scene, 321), {0.f});
  DetectorOptions o;
  o.nms.method = NmsMethod::kNone;
  o.max_levels = 1;
  const auto plain = PedestrianDetector(std::make_shared<scoring::CascadeWindowScorer>(w, "w"), o)
                         .Detect(scene);
  ASSERT_GT(plain.size(), 20u);
  std::vector<float> scores;
  for (const auto& d : plain) scores.push_back(d.score);
  std::sort(scores.begin(), scores.end());
  const float floor = scores[scores.size() / 2];
  const auto op = std::make_shared<scoring::CascadeWindowScorer>(w.WithOperatingMinScore(floor), "op");
  EXPECT_EQ(op->DefaultMinScore(), floor);
  const auto kept = PedestrianDetector(op, o).Detect(scene);
  EXPECT_EQ(kept.size(), size_t(std::count_if(scores.begin(), scores.end(),
                                              [&](float s) { return s >= floor; })));
  for (const auto& d : kept) EXPECT_GE(d.score, floor);
  o.min_score = op->DecisionThreshold();
  EXPECT_EQ(PedestrianDetector(op, o).Detect(scene).size(), plain.size());
  const scoring::CascadeWindowScorer paper(w.WithOperatingMinScore(floor), "paper",
                                           cascade::WeightedScore::kConfidence);
  EXPECT_EQ(paper.DefaultMinScore(), paper.DecisionThreshold());
}

// A verifying model re-ranks accepted windows from the frame's pixels before NMS: every
// window is accepted with one score, and only those whose middle cell lies on the red
// "person" rise to the top; a floor above the grey windows' final score keeps only them.
TEST(PedestrianDetectorTest, AVerifierReranksAcceptedWindowsByTheirColour) {
  cv::Mat scene = Scene(4);
  const cv::Rect red(200, 60, 40, 100);
  scene(red).setTo(cv::Scalar(0, 0, 255));
  const cascade::WeightedCascade w = cascade::testing::AcceptAll();
  DetectorOptions o;
  o.nms.method = NmsMethod::kNone;
  o.max_levels = 1;
  o.threads = 2;
  const auto plain = PedestrianDetector(std::make_shared<scoring::CascadeWindowScorer>(w, "w"), o).Detect(scene);
  const auto vs = std::make_shared<scoring::CascadeWindowScorer>(w.WithVerifier(cascade::testing::RedVerifier()), "v");
  const auto verified = PedestrianDetector(vs, o).Detect(scene);
  ASSERT_EQ(verified.size(), plain.size());
  for (const auto& d : plain) EXPECT_EQ(d.score, 1.f);
  // The middle cell (3, 8) of a window at scale 1: its centre in the frame.
  auto middle = [](const Detection& d) { return cv::Point2d(d.window.x + 3 * 8 + 4, d.window.y + 8 * 8 + 4); };
  int high = 0;
  for (const auto& d : verified) {
    if (d.score > 0.9f) {
      ++high;
      EXPECT_TRUE(cv::Rect2d(red.x - 4, red.y - 4, red.width + 8, red.height + 8).contains(middle(d)))
          << d.window;
    } else {
      EXPECT_FLOAT_EQ(d.score, 0.75f);
      EXPECT_FALSE(cv::Rect2d(red.x + 4, red.y + 4, red.width - 8, red.height - 8).contains(middle(d)))
          << d.window;
    }
  }
  EXPECT_GE(high, 4 * 11);  // at least the windows whose middle cell lies wholly inside
  EXPECT_GT(verified.front().score, 0.9f);  // best first
  o.min_score = 0.9f;
  const auto floored = PedestrianDetector(vs, o).Detect(scene);
  EXPECT_EQ(int(floored.size()), high);
  o.threads = 1;
  EXPECT_EQ(PedestrianDetector(vs, o).Detect(scene).size(), floored.size());
}

// Any WindowScorer: a template scorer (its weights are the descriptor of one window of the
// image) scores that window best; with the person-in-window convention its box is 0.75 of
// the window's height (96 px), 0.41 of that wide, centred on the window.
TEST(PedestrianDetectorTest, ALinearScorerFindsItsTemplateWindowAndReportsItsPersonBox) {
  cv::Mat img(240, 200, CV_8UC1);
  cv::RNG(4).fill(img, cv::RNG::UNIFORM, 0, 255);
  const hog::HogOptions h;
  const auto grid = hog::HogExtractor(h).Compute(img);
  const int cx = 7, cy = 9;  // window at pixel (56, 72)
  const auto scorer = std::make_shared<scoring::LinearWindowScorer>("template", grid.WindowDescriptor(cx, cy), 0.f, h);
  DetectorOptions o;
  o.max_levels = 1;  // scale 1
  o.interpolation = hog::PyramidInterpolation::kAreaWhenShrinking;
  o.box = BoxConvention::kPersonInWindow;
  DetectionStats stats;
  const auto found = PedestrianDetector(scorer, o).Detect(img, &stats);
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(stats.windows, int64_t(grid.windows_x()) * grid.windows_y());
  EXPECT_TRUE(stats.rejected_at.empty());  // not a cascade
  const cv::Rect2d b = found[0].box;
  EXPECT_NEAR(b.height, 96, 1e-9);
  EXPECT_NEAR(b.width, 0.41 * 96, 1e-9);
  EXPECT_NEAR(b.x + b.width / 2, 56 + 32, 1e-9);
  EXPECT_NEAR(b.y + b.height / 2, 72 + 64, 1e-9);
  EXPECT_EQ(found[0].window, cv::Rect2d(56, 72, 64, 128));  // kept next to the person box
  EXPECT_EQ(found[0].stages_passed, 0);
  // NMS left no two boxes overlapping by more than the threshold.
  for (size_t i = 0; i < found.size(); ++i)
    for (size_t j = i + 1; j < found.size(); ++j)
      EXPECT_LE(IntersectionOverUnion(found[i].box, found[j].box), o.nms.iou_threshold);
  // The window convention reports the window itself.
  o.box = BoxConvention::kWindow;
  EXPECT_EQ(PedestrianDetector(scorer, o).Detect(img)[0].box, cv::Rect2d(56, 72, 64, 128));
  // A score floor above every score leaves nothing.
  o.min_score = found[0].score + 1;
  EXPECT_TRUE(PedestrianDetector(scorer, o).Detect(img).empty());
}

float Dot(const std::vector<float>& a) {
  float s = 0;
  for (float v : a) s += v * v;
  return s;
}

// pad_px: a window may cross the image's border. The template is the window of the padded
// image at (-16, 16) in the image's co-ordinates (its left quarter outside): without padding
// no window can be there, with it the detector finds exactly that window, clipped.
TEST(PedestrianDetectorTest, PaddingFindsAPersonWhoseWindowCrossesTheBorder) {
  cv::Mat img(240, 200, CV_8UC1);
  cv::RNG(7).fill(img, cv::RNG::UNIFORM, 0, 255);
  const int pad = 16;
  cv::Mat padded;
  cv::copyMakeBorder(img, padded, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  const hog::HogOptions h;
  const auto grid = hog::HogExtractor(h).Compute(padded);
  const std::vector<float> w = grid.WindowDescriptor(0, 4);  // padded pixel (0, 32)
  // Only windows (nearly) identical to the template pass.
  const auto scorer = std::make_shared<scoring::LinearWindowScorer>("edge", w, -0.98f * Dot(w), h);
  DetectorOptions o;
  o.max_levels = 1;
  EXPECT_TRUE(PedestrianDetector(scorer, o).Detect(img).empty());
  o.pad_px = pad;
  const PedestrianDetector padded_detector(scorer, o);
  const auto found = padded_detector.Detect(img);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].box, cv::Rect2d(0, 16, 48, 128));  // (-16, 16, 64, 128) clipped
  EXPECT_EQ(found[0].window, cv::Rect2d(-16, 16, 64, 128));  // the window, unclipped
  // Colour images take the same path.
  cv::Mat colour;
  cv::cvtColor(img, colour, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(padded_detector.Detect(colour).size(), 1u);
  o.pad_px = -1;
  EXPECT_THROW(PedestrianDetector(scorer, o), std::invalid_argument);
}

// min_object_height below the window height upsamples: a person half the window's size
// (a 32 x 64 window's worth) is found at its place; without it every box is at least
// 64 x 128, so none can match it.
TEST(PedestrianDetectorTest, UpsamplingFindsAPersonSmallerThanTheWindow) {
  cv::Mat big(240, 200, CV_8UC1);
  cv::RNG(11).fill(big, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(big, big, {0, 0}, 4);  // structure that survives halving
  cv::normalize(big, big, 0, 255, cv::NORM_MINMAX);
  const hog::HogOptions h;
  const std::vector<float> w = hog::HogExtractor(h).Compute(big).WindowDescriptor(7, 9);  // (56, 72)
  cv::Mat small;
  cv::resize(big, small, {100, 120}, 0, 0, cv::INTER_AREA);
  const cv::Rect2d person(28, 36, 32, 64);
  const auto scorer = std::make_shared<scoring::LinearWindowScorer>("small", w, 0.f, h);
  DetectorOptions o;
  o.max_levels = 1;
  o.min_object_height = 64;  // first level: x2
  const auto found = PedestrianDetector(scorer, o).Detect(small);
  ASSERT_FALSE(found.empty());
  EXPECT_GT(IntersectionOverUnion(found[0].box, person), 0.7) << found[0].box;
  o.min_object_height = 0;
  for (const Detection& d : PedestrianDetector(scorer, o).Detect(small))
    EXPECT_LT(IntersectionOverUnion(d.box, person), 0.5) << d.box;
}

class PedestrianDetectorSimdTest : public ::testing::TestWithParam<hog::SimdTarget> {};

// Every SIMD target finds the baseline target's detections: the shipped model on frames of
// vtest.avi at the benchmark's size (the real case), and the median cascade on a synthetic
// scene (about half the windows accepted, so every borderline window counts). Boxes are
// equal; scores equal to rounding (the baseline sums a cell's votes in another order).
TEST_P(PedestrianDetectorSimdTest, FindsTheBaselineTargetsDetections) {
  LOOKOUT_REQUIRE_SIMD(GetParam());
  const std::filesystem::path model_path =
      std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "inria_scene15_weighted.lkm";
  const cascade::Model model = cascade::LoadModel(model_path);
  std::vector<std::pair<std::shared_ptr<const scoring::WindowScorer>, cv::Mat>> cases;
  const cv::Mat scene = Scene(5);
  cases.emplace_back(Scorer(MedianCascade(scene, 777)), scene);
  const auto shipped = std::make_shared<scoring::CascadeWindowScorer>(*model.weighted, "shipped");
  cv::VideoCapture video("/usr/share/doc/opencv-doc/examples/data/vtest.avi");
  cv::Mat frame;
  for (int i = 0; i < 40 && video.read(frame); ++i) {
    if (i % 10 != 0) continue;
    cv::Mat small;
    cv::resize(frame, small, {572, 434}, 0, 0, cv::INTER_AREA);
    cases.emplace_back(shipped, small);
  }
  if (cases.size() == 1)
    std::printf("[   NOTE   ] vtest.avi missing (package opencv-doc): the synthetic scene only\n");
  DetectorOptions o;
  o.nms.method = NmsMethod::kNone;  // every accepted window, not only the merged ones
  size_t total = 0;
  for (const auto& [scorer, image] : cases) {
    const PedestrianDetector det(scorer, o);
    std::vector<Detection> base;
    {
      const hog::ScopedSimdTarget t(hog::SimdTarget::kBaseline);
      base = det.Detect(image);
    }
    const hog::ScopedSimdTarget t(GetParam());
    const std::vector<Detection> got = det.Detect(image);
    ASSERT_EQ(got.size(), base.size());
    auto key = [](const Detection& a, const Detection& b) {
      return std::tie(a.box.width, a.box.y, a.box.x) < std::tie(b.box.width, b.box.y, b.box.x);
    };
    std::vector<Detection> g = got, b = base;
    std::sort(g.begin(), g.end(), key);
    std::sort(b.begin(), b.end(), key);
    for (size_t i = 0; i < g.size(); ++i) {
      EXPECT_EQ(g[i].box, b[i].box);
      EXPECT_NEAR(g[i].score, b[i].score, 1e-4);
    }
    total += got.size();
  }
  EXPECT_GT(total, 100u);
}

INSTANTIATE_TEST_SUITE_P(Targets, PedestrianDetectorSimdTest, LOOKOUT_ALL_SIMD_TARGETS);

}  // namespace
}  // namespace lookout::vision
