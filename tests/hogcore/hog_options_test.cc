#include "hogcore/hog_options.h"

#include <gtest/gtest.h>

namespace lookout::hog {
namespace {

TEST(HogOptionsTest, DefaultsAreDalalTriggs) {
  const HogOptions o;
  EXPECT_NO_THROW(o.Validate());
  EXPECT_EQ(o.BlocksPerWindowX(), 7);
  EXPECT_EQ(o.BlocksPerWindowY(), 15);
  EXPECT_EQ(o.DescriptorSize(), 3780);
  EXPECT_FALSE(o.spatial_interpolation);
  EXPECT_TRUE(HogOptions::OpenCvCompatible().spatial_interpolation);
  EXPECT_TRUE(HogOptions::OpenCvCompatible().gaussian_block_weight);
}

TEST(HogOptionsTest, ValidateNamesTheFieldAndTheValue) {
  auto expect_bad = [](HogOptions o, const std::string& field, const std::string& value) {
    try {
      o.Validate();
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field + " = " + value), std::string::npos) << e.what();
    }
  };
  HogOptions o;
  o.cell_size = 1;
  expect_bad(o, "cell_size", "1");
  o = {};
  o.bins = 0;
  expect_bad(o, "bins", "0");
  o = {};
  o.block_stride = 12;
  expect_bad(o, "block_stride", "12");
  o = {};
  o.window_height = 125;
  expect_bad(o, "window_height", "125");
  o = {};
  o.l2hys_clip = 0.f;
  expect_bad(o, "l2hys_clip", "0");
}

TEST(HogOptionsTest, OtherGeometriesGiveTheirDescriptorSizes) {
  HogOptions o;
  o.block_stride = 16;
  EXPECT_NO_THROW(o.Validate());
  EXPECT_EQ(o.DescriptorSize(), 4 * 8 * 36);
  o = {};
  o.window_width = 48;
  o.window_height = 96;
  o.bins = 12;
  EXPECT_EQ(o.DescriptorSize(), 5 * 11 * 48);
}

}  // namespace
}  // namespace lookout::hog
