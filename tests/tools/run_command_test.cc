// `lookout run`: the command's flags, outputs and exit codes (the session itself is
// tests/tools/run/robot_session_test.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

TEST(RunCommandTest, ShortStaticScenarioWritesSummaryAndJsonLines) {
  const auto dir = testing::ScratchDir("run");
  const auto r = testing::RunLookout(
      "run --scenario static --duration 2 --quiet --summary '" + (dir / "s.json").string() +
      "' --jsonl '" + (dir / "c.jsonl").string() + "' --ptu emulator");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string summary = ReadFile(dir / "s.json");
  for (const char* key : {"target_correct_fraction", "target_in_view_fraction",
                          "identified_fraction", "cycles", "realtime_factor"})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  EXPECT_NE(summary.find("\"identified_fraction\": null"), std::string::npos);  // no crops
  const std::string lines = ReadFile(dir / "c.jsonl");
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 80);  // 2 s at 40 Hz
}

TEST(RunCommandTest, UsageErrorsExitWithTwo) {
  EXPECT_EQ(testing::RunLookout("run").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("run --scenario static --rule sideways").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("run --scenario static --config x.yml").exit_code, 2);
}

}  // namespace
}  // namespace lookout
