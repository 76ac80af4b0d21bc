#include "common/invalid_option.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace lookout {
namespace {

TEST(InvalidOptionTest, NamesTheStructTheFieldTheValueAndWhatItMustBe) {
  try {
    ThrowInvalidOption("OccupancyGridOptions", "resolution_m", -0.5, "must be > 0");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "OccupancyGridOptions.resolution_m = -0.5: must be > 0");
  }
}

}  // namespace
}  // namespace lookout
