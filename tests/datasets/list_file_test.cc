#include "datasets/list_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

TEST(ListFileTest, ReadsPathsRelativeToTheRootWithTheirLines) {
  const auto dir = testing::ScratchDir("list");
  std::ofstream(dir / "a.lst") << "# crops\n96X160H96/Train/pos/crop001.png\r\n\n"
                               << "  spaced/name.png  \n/abs/olute.png\n";
  const auto e = ReadListFile(dir / "a.lst", "/data/root");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].path, std::filesystem::path("/data/root/96X160H96/Train/pos/crop001.png"));
  EXPECT_EQ(e[0].line, 2);
  EXPECT_EQ(e[1].path, std::filesystem::path("/data/root/spaced/name.png"));
  EXPECT_EQ(e[1].line, 4);
  EXPECT_EQ(e[2].path, std::filesystem::path("/abs/olute.png"));
}

TEST(ListFileTest, MissingListNamesTheFile) {
  try {
    ReadListFile("/no/such/list.lst", "/");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/list.lst"), std::string::npos);
  }
}

TEST(ListFileTest, ReadsTheSharedSplits) {
  LOOKOUT_REQUIRE_DATA("inria-person/pos_train.lst");
  const auto root = testing::DataRoot() / "inria-person";
  const auto train = ReadListFile(root / "pos_train.lst", root);
  const auto val = ReadListFile(root / "pos_val.lst", root);
  EXPECT_EQ(train.size(), 1712u);
  EXPECT_EQ(val.size(), 250u);
  // The split is by photograph: no source photograph on both sides.
  auto source = [](const ListEntry& e) {
    const std::string s = e.path.stem().string();
    return s.substr(0, s.size() - 1);
  };
  std::set<std::string> sources;
  for (const auto& e : train) sources.insert(source(e));
  for (const auto& e : val) EXPECT_EQ(sources.count(source(e)), 0u) << e.path;
}

}  // namespace
}  // namespace lookout::datasets
