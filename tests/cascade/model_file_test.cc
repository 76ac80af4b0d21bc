#include "cascade/model_file.h"

#include <gtest/gtest.h>

#include <boost/crc.hpp>
#include <cstdio>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/atomic_file.h"
#include "tests/cascade/cascade_test_util.h"
#include "tests/test_support.h"

namespace lookout::cascade {
namespace {

ClassicalCascade Sample() {
  ClassicalCascade c = testing::RandomCascade(4, 9, 31);
  return c.WithProvenance({"lookout test", "2024-01-01T00:00:00Z", "synthetic", "stages=4", ""});
}

std::string Message(const std::string& bytes) {
  try {
    ParseModel(bytes, "m.lkm");
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelFileTest, ClassicalRoundTripIsBitExact) {
  const ClassicalCascade c = Sample();
  const auto dir = lookout::testing::ScratchDir("m");
  SaveModel(dir / "c.lkm", c);
  const Model m = LoadModel(dir / "c.lkm");
  EXPECT_EQ(m.kind, CascadeRule::kClassical);
  EXPECT_FALSE(m.weighted.has_value());
  ASSERT_EQ(m.classical, c);  // stumps, alphas, HOG options and provenance
  for (size_t k = 0; k < c.num_stages(); ++k)
    for (size_t j = 0; j < c.stages()[k].size(); ++j)
      EXPECT_EQ(std::memcmp(&c.stages()[k].stumps()[j], &m.classical.stages()[k].stumps()[j],
                            sizeof(Stump)), 0);
  EXPECT_EQ(SerializeModel(m.classical), ReadFile(dir / "c.lkm"));
}

TEST(ModelFileTest, WeightedRoundTripIsBitExact) {
  const WeightedCascade w(Sample(), {0.01f, 0.1234567f, 0.3f, 0.31f});
  const auto dir = lookout::testing::ScratchDir("m");
  SaveModel(dir / "w.lkm", w);
  const Model m = LoadModel(dir / "w.lkm");
  ASSERT_TRUE(m.weighted.has_value());
  EXPECT_EQ(m.kind, CascadeRule::kWeighted);
  EXPECT_EQ(*m.weighted, w);
  EXPECT_EQ(LoadWeightedModel(dir / "w.lkm"), w);
}

// A cascade of a stump stage and a tree stage is written as format 2 with the splits and
// read back bit for bit; a stump model stays format 1 (older builds read it); splits in a
// format-1 file, or a tree without its two leaves, are refused with the field named.
TEST(ModelFileTest, TreesRoundTripAsFormatTwo) {
  const ClassicalCascade s = Sample();
  EXPECT_EQ(ModelFormatVersionOf(s), 1);
  EXPECT_NE(SerializeModel(s).find("\nformat 1\n"), std::string::npos);
  std::vector<Stage> stages = s.stages();
  stages.emplace_back(std::vector<Split>{{17, 0.125f}, {3000, 0.0625f}},
                      std::vector<Stump>{{5, 0.1f, -0.5f, 0.75f}, {6, 0.2f, 0.25f, -1.f},
                                         {7, 0.3f, 1.5f, -0.5f}, {8, 0.05f, -2.f, 2.f}},
                      0.5f);
  const ClassicalCascade t(s.hog(), stages, s.provenance());
  EXPECT_EQ(ModelFormatVersionOf(t), 2);
  const WeightedCascade w(t, {0.01f, 0.02f, 0.03f, 0.04f, 0.05f});
  const std::string bytes = SerializeModel(w);
  EXPECT_NE(bytes.find("\nformat 2\n"), std::string::npos);
  const Model m = ParseModel(bytes, "t.lkm");
  ASSERT_TRUE(m.weighted.has_value());
  EXPECT_EQ(*m.weighted, w);
  EXPECT_TRUE(m.classical.stages().back().trees());
  EXPECT_EQ(SerializeModel(*m.weighted), bytes);

  std::string v1 = bytes;
  v1.replace(v1.find("format 2"), 8, "format 1");
  std::string msg = Message(v1);
  EXPECT_NE(msg.find("stages[4].splits"), std::string::npos) << msg;
  EXPECT_NE(msg.find("format version 2"), std::string::npos) << msg;
}

TEST(ModelFileTest, ClassicalFileIsNotAWeightedModel) {
  const auto dir = lookout::testing::ScratchDir("m");
  SaveModel(dir / "c.lkm", Sample());
  EXPECT_THROW(LoadWeightedModel(dir / "c.lkm"), ModelFileError);
}

TEST(ModelFileTest, RejectsATruncatedFile) {
  const std::string bytes = SerializeModel(Sample());
  EXPECT_NE(Message(bytes.substr(0, bytes.size() - 100)).find("truncated"), std::string::npos);
  EXPECT_NE(Message(bytes.substr(0, 30)).find("truncated"), std::string::npos);
}

TEST(ModelFileTest, RejectsACorruptedFile) {
  std::string bytes = SerializeModel(Sample());
  bytes[bytes.size() / 2] ^= 0x04;
  const std::string m = Message(bytes);
  EXPECT_NE(m.find("corrupted"), std::string::npos) << m;
  EXPECT_NE(m.find("checksum"), std::string::npos) << m;
}

TEST(ModelFileTest, RejectsAnotherFormatVersion) {
  std::string bytes = SerializeModel(Sample());
  bytes.replace(bytes.find("format 1"), 8, "format 9");
  const std::string m = Message(bytes);
  EXPECT_NE(m.find("format version 9"), std::string::npos) << m;
  EXPECT_NE(m.find("reads versions 1 to 3"), std::string::npos) << m;
}

TEST(ModelFileTest, RejectsAFileThatIsNoModel) {
  EXPECT_NE(Message("P6\n64 128\n255\n....").find("not a lookout model"), std::string::npos);
  EXPECT_NE(Message("").find("not a lookout model"), std::string::npos);
}

// Re-wraps a payload with a correct header (size and CRC-32), as a buggy writer would.
std::string Wrap(const std::string& kind, const std::string& payload) {
  boost::crc_32_type crc;
  crc.process_bytes(payload.data(), payload.size());
  char hex[16];
  std::snprintf(hex, sizeof hex, "%08x", crc.checksum());
  return "LOOKOUT-CASCADE-MODEL\nformat 1\nkind " + kind + "\npayload-bytes " +
         std::to_string(payload.size()) + "\ncrc32 " + hex + "\n\n" + payload;
}

// The operating point is an optional field of the weighted section: absent, the file is
// what it was; present, it round-trips bit for bit; outside [L - 0.5, L] it is refused.
TEST(ModelFileTest, OperatingPointRoundTripsAndIsChecked) {
  const WeightedCascade w(Sample(), {0.01f, 0.1234567f, 0.3f, 0.31f});
  EXPECT_EQ(SerializeModel(w).find("operating_min_score"), std::string::npos);
  const WeightedCascade op = w.WithOperatingMinScore(3.8123457f);
  const std::string bytes = SerializeModel(op);
  const Model m = ParseModel(bytes, "op.lkm");
  ASSERT_TRUE(m.weighted.has_value());
  EXPECT_EQ(*m.weighted, op);
  EXPECT_EQ(*m.weighted->operating_min_score(), 3.8123457f);
  EXPECT_NE(bytes.find("\nformat 1\n"), std::string::npos);  // stumps: still format 1
  std::string payload = bytes.substr(bytes.find("\n\n") + 2);
  const size_t at = payload.find("3.8123457");
  ASSERT_NE(at, std::string::npos);
  payload.replace(at, 9, "4.5000000");
  const std::string msg = Message(Wrap("weighted", payload));
  EXPECT_NE(msg.find("weighted.operating_min_score"), std::string::npos) << msg;
}

// A verified model is format 3 and round-trips bit for bit, its operating point included;
// a verifier's bad fields are named; models without one keep their formats.
TEST(ModelFileTest, AVerifierRoundTripsAsFormatThree) {
  const WeightedCascade w(Sample(), {0.01f, 0.1234567f, 0.3f, 0.31f});
  EXPECT_NE(SerializeModel(w).find("\nformat 1\n"), std::string::npos);
  const int dims = 3780 + 384;
  const Stage stage({Split{dims - 1, 4.5f}},
                    {Stump{3781, -2.5f, -0.75f, 0.5f}, Stump{12, 0.125f, 0.25f, -1.f}}, 0.f);
  const WeightedCascade v = w.WithVerifier(ColourVerifier(hog::HogOptions{}, stage)).WithOperatingMinScore(3.9f);
  const std::string bytes = SerializeModel(v);
  EXPECT_NE(bytes.find("\nformat 3\n"), std::string::npos);
  const Model m = ParseModel(bytes, "v.lkm");
  ASSERT_TRUE(m.weighted.has_value());
  EXPECT_EQ(*m.weighted, v);
  EXPECT_EQ(SerializeModel(*m.weighted), bytes);
  std::string payload = bytes.substr(bytes.find("\n\n") + 2);
  auto wrap3 = [](const std::string& p) {
    std::string b = Wrap("weighted", p);
    return b.replace(b.find("format 1"), 8, "format 3");
  };
  ASSERT_EQ(wrap3(payload), bytes);
  // The same payload under format 2 is refused: a verifier needs 3.
  std::string msg = Message(Wrap("weighted", payload).replace(22, 8, "format 2"));
  EXPECT_NE(msg.find("'verifier'"), std::string::npos) << msg;
  std::string bad = payload;
  bad.replace(bad.find("hog+luv-cells"), 13, "hog+rgb-cells");
  msg = Message(wrap3(bad));
  EXPECT_NE(msg.find("verifier.features"), std::string::npos) << msg;
  bad = payload;
  bad.replace(bad.find("3781"), 4, "5000");
  msg = Message(wrap3(bad));
  EXPECT_NE(msg.find("verifier.stage.stumps[0][0] (feature)"), std::string::npos) << msg;
}

TEST(ModelFileTest, RejectsOutOfRangeContentWithAValidChecksum) {
  const ClassicalCascade c = Sample();
  const std::string bytes = SerializeModel(c);
  const std::string payload = bytes.substr(bytes.find("\n\n") + 2);
  ASSERT_EQ(Wrap("classical", payload), bytes);  // the helper writes what SaveModel writes
  const std::string needle = "[\n     " + std::to_string(c.stages()[0].stumps()[0].feature) + ",";
  std::string bad = payload;
  ASSERT_NE(bad.find(needle), std::string::npos);
  bad.replace(bad.find(needle), needle.size(), "[\n     99999,");
  std::string m = Message(Wrap("classical", bad));
  EXPECT_NE(m.find("stages[0].stumps[0][0] (feature)"), std::string::npos) << m;
  EXPECT_NE(m.find("outside"), std::string::npos) << m;
  // A weighted kind without its section, and betas that do not match the stages.
  m = Message(Wrap("weighted", payload));
  EXPECT_NE(m.find("missing field 'weighted'"), std::string::npos) << m;
  std::string w = SerializeModel(WeightedCascade(c, {0.f, 0.1f, 0.2f, 0.3f}));
  w = w.substr(w.find("\n\n") + 2);
  const size_t at = w.find("0.30000001192092896");
  ASSERT_NE(at, std::string::npos) << w.substr(w.find("beta"), 200);
  w.replace(at, 19, "0.3, 0.4");
  m = Message(Wrap("weighted", w));
  EXPECT_NE(m.find("5 values for 4 stages"), std::string::npos) << m;
}

TEST(ModelFileTest, SaveIsAtomicAndLeavesNoTemporaryFile) {
  const auto dir = lookout::testing::ScratchDir("m");
  SaveModel(dir / "a.lkm", Sample());
  SaveModel(dir / "a.lkm", Sample().Prefix(2));
  EXPECT_EQ(LoadModel(dir / "a.lkm").classical.num_stages(), 2u);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(ModelFileTest, AKillDuringAModelWriteLeavesThePreviousModelLoadable) {
  const auto dir = lookout::testing::ScratchDir("kill");
  const auto p = dir / "cascade.lkm";
  SaveModel(p, Sample().Prefix(2));
  SaveModel(dir / "next.lkm", Sample());
  ASSERT_TRUE(lookout::testing::KillWhileWriting(p, ReadFile(dir / "next.lkm")));
  const Model m = LoadModel(p);
  EXPECT_EQ(m.classical.num_stages(), 2u);
  EXPECT_TRUE(m.classical.SameClassifier(Sample().Prefix(2)));
}

TEST(ModelFileTest, MissingFileIsReported) {
  try {
    LoadModel("/nonexistent/x.lkm");
    FAIL();
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.lkm"), std::string::npos);
  }
}

}  // namespace
}  // namespace lookout::cascade
