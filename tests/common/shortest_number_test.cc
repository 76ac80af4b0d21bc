#include "common/shortest_number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace lookout {
namespace {

TEST(ShortestNumberTest, WritesTheShortestTextThatReadsBackTheSame) {
  EXPECT_EQ(ShortestText(0.1), "0.1");
  EXPECT_EQ(ShortestText(0.1f), "0.1");  // as a float, not 0.10000000149011612
  EXPECT_EQ(ShortestText(static_cast<double>(0.1f)), "0.10000000149011612");
  EXPECT_EQ(ShortestText(-2.0), "-2");
  EXPECT_EQ(ShortestText(1e300), "1e+300");
  EXPECT_EQ(ShortestText(std::numeric_limits<double>::infinity()), "inf");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 2000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<int>(rng() % 40) - 20);
    EXPECT_EQ(std::stod(ShortestText(v)), v) << ShortestText(v);
    const float f = static_cast<float>(v);
    EXPECT_EQ(std::stof(ShortestText(f)), f) << ShortestText(f);
  }
}

}  // namespace
}  // namespace lookout
