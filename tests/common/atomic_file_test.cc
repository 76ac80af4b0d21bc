#include "common/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/test_support.h"

namespace lookout {
namespace {

size_t FilesIn(const std::filesystem::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFileTest, WritesAndReplacesWholeFiles) {
  const auto dir = testing::ScratchDir("write");
  const auto p = dir / "sub" / "model.bin";
  WriteFileAtomically(p, std::string_view("first"));
  EXPECT_EQ(ReadFile(p), "first");
  WriteFileAtomically(p, std::string_view("second, longer"));
  EXPECT_EQ(ReadFile(p), "second, longer");
  EXPECT_EQ(FilesIn(dir / "sub"), 1u);  // no temporary left behind
}

TEST(AtomicFileTest, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  const auto dir = testing::ScratchDir("fail");
  const auto p = dir / "checkpoint.json";
  WriteFileAtomically(p, std::string_view("good"));
  EXPECT_THROW(WriteFileAtomically(p,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("interrupted");
                                   }),
               std::runtime_error);
  EXPECT_EQ(ReadFile(p), "good");
  EXPECT_EQ(FilesIn(dir), 1u);
}

TEST(AtomicFileTest, AWriterKilledHalfwayLeavesTheOldFileWhole) {
  const auto dir = testing::ScratchDir("kill");
  const auto p = dir / "checkpoint.json";
  WriteFileAtomically(p, std::string_view("the previous content"));
  const std::string next(1 << 20, 'n');
  ASSERT_TRUE(testing::KillWhileWriting(p, next));
  EXPECT_EQ(ReadFile(p), "the previous content");
  // The killed writer's temporary is left (hidden, never read); it holds the half that was
  // written and does not stop the next write.
  size_t temporaries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().starts_with(".checkpoint.json.tmp")) {
      ++temporaries;
      EXPECT_EQ(std::filesystem::file_size(e.path()), next.size() / 2);
    }
  EXPECT_EQ(temporaries, 1u);
  WriteFileAtomically(p, std::string_view(next));
  EXPECT_EQ(ReadFile(p), next);
}

TEST(AtomicFileTest, ErrorsNameTheFile) {
  try {
    ReadFile("/no/such/file.txt");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/file.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace lookout
