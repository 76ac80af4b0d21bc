#include "common/npy.h"

#include <gtest/gtest.h>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

// A header for `shape` (e.g. "(0,)") and `data_bytes` zero bytes after it.
std::string NpyBytes(const std::string& shape, size_t data_bytes) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string b = "\x93NUMPY\x01";
  b += '\0';
  b += char(header.size() & 0xff);
  b += char(header.size() >> 8);
  return b + header + std::string(data_bytes, '\0');
}

TEST(NpyTest, AnEmptyArrayReadsAsEmpty) {
  const auto p = testing::ScratchDir("empty") / "e.npy";
  WriteFileAtomically(p, NpyBytes("(0,)", 0));
  const NpyArray a = ReadNpyFloat32(p);
  EXPECT_EQ(a.shape, (std::vector<size_t>{0}));
  EXPECT_TRUE(a.data.empty());
}

TEST(NpyTest, AShapeLargerThanTheFileIsRejectedNotWrappedAround) {
  const auto dir = testing::ScratchDir("big");
  // 2^62 * 4 values * 4 bytes wraps to 0 in 64 bits: it must not pass as an empty array.
  for (const std::string shape : {"(4611686018427387904, 4)", "(99999999999999999999999, 1)",
                                  "(65536, 65536, 65536, 65536)"}) {
    const auto p = dir / "x.npy";
    WriteFileAtomically(p, NpyBytes(shape, 0));
    try {
      ReadNpyFloat32(p);
      ADD_FAILURE() << shape << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  }
}

// Every input the fuzzer found (fuzz/regressions/npy/) is read or rejected cleanly.
TEST(NpyTest, ReplaysTheFuzzersFindings) {
  EXPECT_GE(testing::ReplayFuzzFindings("npy", [](const auto& p) { ReadNpyFloat32(p); }), 1);
}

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
