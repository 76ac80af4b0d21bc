#include "train/checkpoint.h"

#include <gtest/gtest.h>

#include <string>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout::train {
namespace {

Checkpoint Sample() {
  Checkpoint c;
  c.options = "stages=2";
  c.options_hash = 12345678901234567890ull;
  c.data_hash = 42;
  c.stages_done = 1;
  c.expected_acceptance = 0.5;
  StageStats s;
  s.stage = 1;
  s.weak = 3;
  s.positives = 10;
  s.negatives = 20;
  s.windows_scanned = 5000000000LL;
  s.windows_accepted = 7;
  c.stats.push_back(s);
  return c;
}

TEST(CheckpointTest, RoundTrips) {
  const auto dir = lookout::testing::ScratchDir("rt");
  Sample().Save(dir);
  const Checkpoint c = Checkpoint::Load(dir);
  EXPECT_EQ(c.options_hash, 12345678901234567890ull);
  EXPECT_EQ(c.stages_done, 1);
  ASSERT_EQ(c.stats.size(), 1u);
  EXPECT_EQ(c.stats[0].weak, 3);
  EXPECT_EQ(c.stats[0].windows_scanned, 5000000000LL);
}

// Integer fields holding a float, an out-of-range number or another type are rejected
// naming the file and the field (a float such as 4.9e61 used to be converted to int:
// undefined behaviour, found by the fuzzer).
TEST(CheckpointTest, IntegerFieldsMustBeIntegersInRange) {
  const auto dir = lookout::testing::ScratchDir("int");
  Sample().Save(dir);
  const std::string good = ReadFile(Checkpoint::PathIn(dir));
  const std::string field = "\"weak\": 3";
  ASSERT_NE(good.find(field), std::string::npos) << good;
  for (const std::string bad : {"4.88889e+61", "3.5", "\"3\"", "9999999999", "-9999999999"}) {
    std::string text = good;
    text.replace(text.find(field), field.size(), "\"weak\": " + bad);
    WriteFileAtomically(Checkpoint::PathIn(dir), text);
    try {
      Checkpoint::Load(dir);
      ADD_FAILURE() << "weak = " << bad << " was accepted";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("checkpoint.json"), std::string::npos) << what;
      EXPECT_NE(what.find("weak"), std::string::npos) << what;
    }
  }
}

// Every input the fuzzer found (fuzz/regressions/checkpoint/) is read or rejected cleanly.
TEST(CheckpointTest, ReplaysTheFuzzersFindings) {
  int n = 0;
  const int replayed = lookout::testing::ReplayFuzzFindings("checkpoint", [&n](const auto& p) {
    const auto scratch = lookout::testing::ScratchDir("replay" + std::to_string(n++));
    WriteFileAtomically(Checkpoint::PathIn(scratch), ReadFile(p));
    Checkpoint::Load(scratch);
  });
  EXPECT_GE(replayed, 1);
}

}  // namespace
}  // namespace lookout::train
