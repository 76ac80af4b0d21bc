// `lookout hog` end to end: the .npy it writes, skipped entries, errors and exit codes.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <fstream>

#include "common/npy.h"
#include "hogcore/hog_extractor.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

cv::Mat Crop(uint32_t seed) {
  cv::Mat img(160, 96, CV_8UC3);
  cv::RNG(seed).fill(img, cv::RNG::UNIFORM, 0, 256);
  return img;
}

TEST(HogCommandTest, ListWritesOneRowPerUsableCropAndCountsTheRest) {
  const auto dir = testing::ScratchDir("list");
  std::ofstream list(dir / "crops.lst");
  for (uint32_t i = 0; i < 3; ++i) {
    cv::imwrite((dir / ("ok" + std::to_string(i) + ".png")).string(), Crop(i));
    list << "ok" << i << ".png\n";
  }
  std::ofstream(dir / "corrupt.png") << "not a png";
  cv::imwrite((dir / "small.png").string(), cv::Mat(100, 60, CV_8UC3, cv::Scalar::all(9)));
  list << "corrupt.png\nmissing.png\nsmall.png\n";
  list.close();
  const auto r = testing::RunLookout("hog --list '" + (dir / "crops.lst").string() + "' --root '" +
                                     dir.string() + "' --output '" + (dir / "f.npy").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 images, 3 skipped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("crops.lst:4: skipped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing.png"), std::string::npos) << r.output;
  const NpyArray a = ReadNpyFloat32(dir / "f.npy");
  ASSERT_EQ(a.shape, (std::vector<size_t>{3, 3780}));
  const hog::HogExtractor hog;
  for (uint32_t i = 0; i < 3; ++i) {
    const auto expected = hog.ComputeWindow(Crop(i), {16, 16});
    for (size_t k = 0; k < 3780; ++k) ASSERT_EQ(a.data[i * 3780 + k], expected[k]) << i << "," << k;
  }
}

TEST(HogCommandTest, NumpyLoadsTheSharedCrops) {
  LOOKOUT_REQUIRE_DATA("inria-person/pos_val.lst");
  if (std::system("/usr/bin/python3 -c 'import numpy' 2>/dev/null") != 0)
    GTEST_SKIP() << "python3-numpy missing (scripts/setup.sh installs it)";
  const auto dir = testing::ScratchDir("numpy");
  const auto root = testing::DataRoot() / "inria-person";
  const auto out = dir / "val.npy";
  const auto r = testing::RunLookout("hog --list '" + (root / "pos_val.lst").string() +
                                     "' --root '" + root.string() + "' --output '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string py = "/usr/bin/python3 -c \"import numpy as np; a = np.load('" + out.string() +
                         "'); assert a.shape == (250, 3780) and a.dtype == np.float32, a.shape; "
                         "assert (a >= 0).all() and (a <= 1).all()\"";
  EXPECT_EQ(std::system(py.c_str()), 0);
}

TEST(HogCommandTest, ImageWritesEveryWindowOfTheDenseGrid) {
  const auto dir = testing::ScratchDir("image");
  cv::Mat img(200, 150, CV_8UC1);
  cv::RNG(5).fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::imwrite((dir / "img.png").string(), img);
  const auto r = testing::RunLookout("hog --image '" + (dir / "img.png").string() + "' --output '" +
                                     (dir / "all.npy").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const NpyArray a = ReadNpyFloat32(dir / "all.npy");
  // (150 - 64) / 8 + 1 = 11 columns (the last 6 pixels hold no whole cell), 10 rows.
  ASSERT_EQ(a.shape, (std::vector<size_t>{11 * 10, 3780}));
  const auto grid = hog::HogExtractor().Compute(cv::imread((dir / "img.png").string()));
  const auto w = grid.WindowDescriptor(3, 2);
  for (size_t k = 0; k < 3780; ++k) ASSERT_EQ(a.data[(2 * 11 + 3) * 3780 + k], w[k]);
}

TEST(HogCommandTest, BadInputNamesTheFileOrOptionAndFails) {
  const auto dir = testing::ScratchDir("bad");
  std::ofstream(dir / "corrupt.jpg") << "garbage";
  cv::imwrite((dir / "small.png").string(), cv::Mat(100, 50, CV_8UC1, cv::Scalar(3)));
  auto r = testing::RunLookout("hog --image '" + (dir / "corrupt.jpg").string() + "' --output x.npy");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("corrupt.jpg"), std::string::npos) << r.output;
  r = testing::RunLookout("hog --image '" + (dir / "small.png").string() + "' --output x.npy");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("small.png"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("smaller than"), std::string::npos) << r.output;
  r = testing::RunLookout("hog --imagez foo.png");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--imagez"), std::string::npos) << r.output;
  r = testing::RunLookout("hog --image a.png --bins nine --output x.npy");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bins"), std::string::npos) << r.output;
  r = testing::RunLookout("hog --image a.png --list b.lst --output x.npy");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists("x.npy"));
}

}  // namespace
}  // namespace lookout
