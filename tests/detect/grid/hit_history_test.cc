// HitHistory: the occupied half of the J-scan counters, over exactly the last 16 scans.
#include <gtest/gtest.h>

#include <bit>
#include <map>
#include <random>
#include <set>

#include "detect/grid/hit_history.h"

namespace lookout::grid {
namespace {

TEST(HitHistoryTest, BitsAreTheScansThatHitTheCellAndForgetAfterSixteen) {
  HitHistory h;
  h.Record(7, 10);
  h.Record(7, 12);
  EXPECT_EQ(h.Bits(7, 12), 0b101);
  EXPECT_EQ(h.Bits(7, 14), 0b10100);
  EXPECT_EQ(h.Bits(7, 25), (1u << 15) | (1u << 13));  // scans 10 and 12
  EXPECT_EQ(h.Bits(7, 27), 1u << 15);  // only scan 12 is left
  EXPECT_EQ(h.Bits(7, 28), 0);
  EXPECT_EQ(h.Bits(8, 12), 0);
}

TEST(HitHistoryTest, MatchesAPlainMapThroughGrowthAndPruning) {
  HitHistory h;
  std::map<uint32_t, std::set<int64_t>> plain;
  std::mt19937 rng(5);
  std::uniform_int_distribution<uint32_t> key(0, 30000);
  for (int64_t scan = 1; scan <= 400; ++scan) {
    std::set<uint32_t> hit;
    for (int i = 0; i < 1000; ++i) hit.insert(key(rng));
    for (uint32_t k : hit) {
      h.Record(k, scan);
      plain[k].insert(scan);
    }
    if (scan % 64 == 0) h.Prune(scan);
    if (scan % 50 == 0)
      for (uint32_t k = 0; k <= 30000; k += 7) {
        uint16_t want = 0;
        for (int64_t t : plain[k])
          if (scan - t < 16) want |= static_cast<uint16_t>(1u << (scan - t));
        ASSERT_EQ(h.Bits(k, scan), want) << "key " << k << " scan " << scan;
      }
  }
  h.Prune(400);
  EXPECT_LE(h.size(), 16000u);  // only cells hit in the last 16 scans are kept
}

}  // namespace
}  // namespace lookout::grid
