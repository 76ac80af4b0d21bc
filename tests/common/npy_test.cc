#include "common/npy.h"

#include <gtest/gtest.h>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

TEST(NpyTest, RoundTripsShapeAndValues) {
  const auto p = testing::ScratchDir("rt") / "a.npy";
  std::vector<float> v(6 * 7);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(i) * 0.25f - 3.f;
  WriteNpyFloat32(p, v, 6, 7);
  const std::string bytes = ReadFile(p);
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ((bytes.size() - v.size() * 4) % 64, 0u);  // header padded to 64 bytes
  const NpyArray a = ReadNpyFloat32(p);
  EXPECT_EQ(a.shape, (std::vector<size_t>{6, 7}));
  EXPECT_EQ(a.data, v);
}

TEST(NpyTest, RejectsShapeMismatchAndDamagedFiles) {
  const auto dir = testing::ScratchDir("bad");
  EXPECT_THROW(WriteNpyFloat32(dir / "x.npy", std::vector<float>(5), 2, 3), std::invalid_argument);
  WriteFileAtomically(dir / "junk.npy", std::string_view("hello"));
  EXPECT_THROW(ReadNpyFloat32(dir / "junk.npy"), std::runtime_error);
  WriteNpyFloat32(dir / "ok.npy", std::vector<float>(12, 1.f), 3, 4);
  const std::string bytes = ReadFile(dir / "ok.npy");
  WriteFileAtomically(dir / "cut.npy", std::string_view(bytes).substr(0, bytes.size() - 4));
  EXPECT_THROW(ReadNpyFloat32(dir / "cut.npy"), std::runtime_error);
}

}  // namespace
}  // namespace lookout
