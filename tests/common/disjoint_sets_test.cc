#include "common/disjoint_sets.h"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

namespace lookout {
namespace {

TEST(DisjointSetsTest, JoinedIndicesShareARootAndOthersKeepTheirOwn) {
  std::vector<int> parent(6);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(FindRoot(parent, i), i);
  parent[FindRoot(parent, 1)] = FindRoot(parent, 0);  // {0, 1}
  parent[FindRoot(parent, 2)] = FindRoot(parent, 1);  // {0, 1, 2}
  parent[FindRoot(parent, 4)] = FindRoot(parent, 5);  // {4, 5}
  EXPECT_EQ(FindRoot(parent, 2), FindRoot(parent, 0));
  EXPECT_EQ(FindRoot(parent, 1), FindRoot(parent, 0));
  EXPECT_EQ(FindRoot(parent, 4), FindRoot(parent, 5));
  EXPECT_NE(FindRoot(parent, 4), FindRoot(parent, 0));
  EXPECT_EQ(FindRoot(parent, 3), 3);
}

TEST(DisjointSetsTest, FindingHalvesALongChain) {
  // 0 <- 1 <- 2 <- ... <- 7: one find from the end leaves every other node a level nearer.
  std::vector<int> parent{0, 0, 1, 2, 3, 4, 5, 6};
  EXPECT_EQ(FindRoot(parent, 7), 0);
  EXPECT_EQ(parent[7], 5);
  EXPECT_EQ(parent[5], 3);
  EXPECT_EQ(parent[3], 1);
  EXPECT_EQ(FindRoot(parent, 7), 0);
}

}  // namespace
}  // namespace lookout
