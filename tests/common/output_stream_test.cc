#include "common/output_stream.h"

#include <gtest/gtest.h>

#include <string>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

// Each line is in the file as soon as Write returns, whole, while the writer is still
// open: what a run interrupted at that point leaves.
TEST(OutputStreamTest, EachLineIsInTheFileWhenWriteReturns) {
  const auto dir = testing::ScratchDir("lines");
  const auto path = dir / "sub" / "out.jsonl";
  LineWriter w(path);
  EXPECT_TRUE(w.is_open());
  EXPECT_EQ(ReadFile(path), "");
  w.Write(R"({"cycle":0})");
  EXPECT_EQ(ReadFile(path), "{\"cycle\":0}\n");
  w.Write(R"({"cycle":1})");
  EXPECT_EQ(ReadFile(path), "{\"cycle\":0}\n{\"cycle\":1}\n");
  EXPECT_EQ(w.lines(), 2);
  LineWriter moved = std::move(w);
  moved.Write("x");
  EXPECT_EQ(ReadFile(path), "{\"cycle\":0}\n{\"cycle\":1}\nx\n");
}

TEST(OutputStreamTest, ClosedWriterWritesNothingAndBadPathNamesTheFile) {
  LineWriter closed;
  EXPECT_FALSE(closed.is_open());
  closed.Write("ignored");
  const auto dir = testing::ScratchDir("bad");
  WriteFileAtomically(dir / "file", "x");
  try {
    LineWriter w(dir / "file" / "below");  // a file is no folder
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("file"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(IsStandardOutput("-"));
  EXPECT_FALSE(IsStandardOutput("./-"));
}

TEST(OutputStreamTest, WriteOutputReplacesTheFileWhole) {
  const auto dir = testing::ScratchDir("doc");
  WriteOutput(dir / "a.json", "{}\n");
  WriteOutput(dir / "a.json", "{\"b\": 1}\n");
  EXPECT_EQ(ReadFile(dir / "a.json"), "{\"b\": 1}\n");
}

}  // namespace
}  // namespace lookout
