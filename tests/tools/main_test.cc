// The `lookout` program's contract: subcommands, --help everywhere, exit statuses.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/test_support.h"

namespace lookout {
namespace {

TEST(LookoutProgramTest, HelpListsCommandsAndEachCommandHasHelp) {
  const auto names = testing::ListedCommands();
  ASSERT_GE(names.size(), 3u);
  EXPECT_NE(std::find(names.begin(), names.end(), "hog"), names.end());
  for (const auto& n : names) {
    const auto r = testing::RunLookout(n + " --help");
    EXPECT_EQ(r.exit_code, 0) << n << ": " << r.output;
    EXPECT_NE(r.output.find("usage: lookout " + n.substr(0, n.find(' '))), std::string::npos)
        << n << ": " << r.output;
  }
}

TEST(LookoutProgramTest, UsageErrorsExitWithStatusTwo) {
  EXPECT_EQ(testing::RunLookout("").exit_code, 2);
  const auto r = testing::RunLookout("no-such-command");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown command 'no-such-command'"), std::string::npos);
  for (const auto& n : testing::ListedCommands()) {
    const auto u = testing::RunLookout(n + " --definitely-not-an-option");
    EXPECT_EQ(u.exit_code, 2) << n << ": " << u.output;
    EXPECT_NE(u.output.find("definitely-not-an-option"), std::string::npos) << n;
  }
}

}  // namespace
}  // namespace lookout
