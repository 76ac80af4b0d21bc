#include "cascade/scoring/linear_window_scorer.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/objdetect.hpp>

#include <fstream>
#include <random>

#include "datasets/list_file.h"
#include "hogcore/hog_extractor.h"
#include "tests/test_support.h"

namespace lookout::scoring {
namespace {

std::vector<cv::Mat> TestImages() {
  std::vector<cv::Mat> out;
  const auto root = testing::DataRoot() / "inria-person";
  if (std::filesystem::exists(root / "pos_val.lst")) {
    const auto list = datasets::ReadListFile(root / "pos_val.lst", root);
    for (size_t i = 0; i < list.size() && out.size() < 4; i += 37)
      out.push_back(cv::imread(list[i].path.string(), cv::IMREAD_COLOR));
  }
  if (out.empty())  // no shared crops: noise stands in
    for (int s = 1; s <= 3; ++s) {
      cv::Mat m(160, 96, CV_8UC3);
      cv::RNG(s).fill(m, cv::RNG::UNIFORM, 0, 255);
      out.push_back(m);
    }
  return out;
}

TEST(LinearWindowScorerTest, OpenCvDefaultScoresEqualOpenCvsOwnDescriptorDotWeights) {
  const auto scorer = LinearWindowScorer::OpenCvDefaultPeople();
  const std::vector<float> det = cv::HOGDescriptor::getDefaultPeopleDetector();
  ASSERT_EQ(det.size(), 3781u);
  const hog::HogExtractor ex(scorer.Hog());
  cv::HOGDescriptor cvhog;  // default: 64x128, gamma on, as getDefaultPeopleDetector expects
  const std::vector<cv::Point> locations = {{0, 0}, {16, 16}, {8, 24}, {32, 32}};
  for (const auto& img : TestImages()) {
    ASSERT_FALSE(img.empty());
    const hog::HogGrid grid = ex.Compute(img);
    std::vector<float> scores;
    scorer.ScoreWindows(grid, &scores);
    std::vector<float> d;
    cvhog.compute(img, d, {8, 8}, {0, 0}, locations);
    ASSERT_EQ(d.size(), locations.size() * 3780);
    for (size_t l = 0; l < locations.size(); ++l) {
      double ref = det[3780];
      for (int k = 0; k < 3780; ++k) ref += double(det[size_t(k)]) * d[l * 3780 + size_t(k)];
      const int cx = locations[l].x / 8, cy = locations[l].y / 8;
      EXPECT_NEAR(scores[size_t(cy) * grid.windows_x() + cx], ref, 2e-3) << "window " << l;
    }
  }
}

TEST(LinearWindowScorerTest, GridScoresEqualDescriptorDotProducts) {
  hog::HogOptions h;
  std::vector<float> w(size_t(h.DescriptorSize()));
  std::mt19937 rng(5);
  for (auto& v : w) v = std::uniform_real_distribution<float>(-1, 1)(rng);
  const LinearWindowScorer s("t", w, -0.5f, h);
  cv::Mat img(150, 100, CV_8UC1);
  cv::RNG(2).fill(img, cv::RNG::UNIFORM, 0, 255);
  const auto grid = hog::HogExtractor(h).Compute(img);
  std::vector<float> scores;
  s.ScoreWindows(grid, &scores);
  ASSERT_EQ(scores.size(), size_t(grid.windows_x() * grid.windows_y()));
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx)
      EXPECT_NEAR(scores[size_t(cy) * grid.windows_x() + cx],
                  s.ScoreDescriptor(grid.WindowDescriptor(cx, cy).data()), 1e-3);
  // A grid of other options is refused.
  const auto other = hog::HogExtractor(hog::HogOptions::OpenCvCompatible()).Compute(img);
  EXPECT_THROW(s.ScoreWindows(other, &scores), std::invalid_argument);
  EXPECT_THROW(LinearWindowScorer("short", {1.f, 2.f}, 0, h), std::invalid_argument);
}

TEST(LinearWindowScorerTest, SaveLoadRoundTripsExactly) {
  const auto dir = testing::ScratchDir("model");
  hog::HogOptions h = hog::HogOptions::OpenCvCompatible();
  h.l2hys_clip = 0.25f;
  std::vector<float> w(size_t(h.DescriptorSize()));
  std::mt19937 rng(7);
  for (auto& v : w) v = std::uniform_real_distribution<float>(-1e-3f, 1e3f)(rng);
  const LinearWindowScorer s("mine", w, 0.123456789f, h, -0.75f);
  s.Save(dir / "m.lsvm");
  const auto back = LinearWindowScorer::Load(dir / "m.lsvm");
  EXPECT_EQ(back.Name(), "mine");
  EXPECT_EQ(back.Hog(), h);
  EXPECT_EQ(back.weights(), w);
  EXPECT_EQ(back.bias(), s.bias());
  EXPECT_EQ(back.DecisionThreshold(), -0.75f);
}

std::string LoadError(const std::filesystem::path& p) {
  try {
    LinearWindowScorer::Load(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(LinearWindowScorerTest, DamagedFilesFailWithFileAndLine) {
  const auto dir = testing::ScratchDir("bad");
  const LinearWindowScorer s("x", std::vector<float>(3780, 0.5f), 1.f, {});
  s.Save(dir / "good.lsvm");
  std::string text;
  {
    std::ifstream in(dir / "good.lsvm");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir / "trunc.lsvm") << text.substr(0, text.size() / 2);
  EXPECT_NE(LoadError(dir / "trunc.lsvm").find("trunc.lsvm:"), std::string::npos);
  EXPECT_NE(LoadError(dir / "trunc.lsvm").find("expected 3780 weights"), std::string::npos);
  std::ofstream(dir / "header.lsvm") << "something else\n";
  EXPECT_NE(LoadError(dir / "header.lsvm").find("header.lsvm:1:"), std::string::npos);
  std::string bad = text;
  bad.replace(bad.find("bias 1"), 6, "bias x");
  std::ofstream(dir / "num.lsvm") << bad;
  EXPECT_NE(LoadError(dir / "num.lsvm").find("num.lsvm:4: not a number"), std::string::npos)
      << LoadError(dir / "num.lsvm");
  std::string hog = text;
  hog.replace(hog.find("bins=9"), 6, "bins=7");
  std::ofstream(dir / "hog.lsvm") << hog;
  EXPECT_NE(LoadError(dir / "hog.lsvm").find("hog.lsvm:6:"), std::string::npos) << LoadError(dir / "hog.lsvm");
  EXPECT_NE(LoadError(dir / "none.lsvm").find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace lookout::scoring
