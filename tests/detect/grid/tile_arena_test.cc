#include "detect/grid/tile_arena.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>

namespace lookout::grid {

TEST(TileArenaTest, BlocksAreZeroedDistinctStableAndChunksHugePageAligned) {
  constexpr size_t kBytes = 24576;
  TileArena arena(kBytes, 256);
  std::set<uintptr_t> starts;
  for (uint32_t i = 0; i < 600; ++i) {  // three chunks
    uint32_t n = 99;
    uint8_t* b = arena.Allocate(&n);
    ASSERT_EQ(n, i);
    ASSERT_EQ(arena.Block(n), b);
    for (size_t k = 0; k < kBytes; k += 997) ASSERT_EQ(b[k], 0) << "block " << i;
    b[0] = static_cast<uint8_t>(i + 1);
    b[kBytes - 1] = static_cast<uint8_t>(i + 2);
    starts.insert(reinterpret_cast<uintptr_t>(b));
    if (i % 256 == 0) {
      EXPECT_EQ(reinterpret_cast<uintptr_t>(b) % TileArena::kHugePage, 0u);
    }
  }
  EXPECT_EQ(starts.size(), 600u);
  EXPECT_EQ(arena.blocks(), 600u);
  EXPECT_EQ(arena.ReservedBytes(), 3 * size_t{6} << 20);
  for (uint32_t i = 0; i < 600; ++i) {  // nothing overlapped or moved
    ASSERT_EQ(arena.Block(i)[0], static_cast<uint8_t>(i + 1));
    ASSERT_EQ(arena.Block(i)[kBytes - 1], static_cast<uint8_t>(i + 2));
  }
  TileArena moved(std::move(arena));
  EXPECT_EQ(moved.blocks(), 600u);
  EXPECT_EQ(moved.Block(599)[0], static_cast<uint8_t>(600));
}

}  // namespace lookout::grid
