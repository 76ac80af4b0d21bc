// `lookout bench grid`: its flags and report lines (no timing is asserted: speed is shown by
// the command itself, as a ratio against the peer in the same run).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/test_support.h"

namespace lookout {
namespace {

const std::string kModel = (std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "legs_v1.lkleg").string();

// With --leg-model, the pipeline is also run with the person-likeness stage, and the report
// says so beside the pipeline without it; --no-legs times the scores only.
TEST(BenchGridCommandTest, LegModelTimesThePipelineWithPersonLikenessBesideIt) {
  const std::string common = "bench grid --scenario static --duration 1 --resolution 0.05 --repeat 1";
  const auto without = testing::RunLookout(common);
  ASSERT_EQ(without.exit_code, 0) << without.output;
  EXPECT_EQ(without.output.find("pipeline with person-likeness"), std::string::npos) << without.output;
  const auto with = testing::RunLookout(common + " --leg-model '" + kModel + "'");
  ASSERT_EQ(with.exit_code, 0) << with.output;
  EXPECT_NE(with.output.find("pipeline with person-likeness (" + kModel + ", leg rules on): "), std::string::npos)
      << with.output;
  EXPECT_NE(with.output.find("segments/scan"), std::string::npos) << with.output;
  EXPECT_NE(with.output.find("ratio to the pipeline without: "), std::string::npos) << with.output;
  const auto scores = testing::RunLookout(common + " --no-legs --leg-model '" + kModel + "'");
  ASSERT_EQ(scores.exit_code, 0) << scores.output;
  EXPECT_NE(scores.output.find(", scores only): "), std::string::npos) << scores.output;
}

TEST(BenchGridCommandTest, AMissingLegModelIsAnErrorNamingTheFile) {
  const auto r = testing::RunLookout("bench grid --duration 1 --repeat 1 --leg-model /nonexistent/legs.lkleg");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent/legs.lkleg"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace lookout
