// Union-find over the indices 0..n-1 of a vector: parent[i] == i marks a root. Used where
// points or cells closer than a distance are joined by single linkage (the moving-object
// detector's clusters, the track scorer's grouped truths).
#pragma once

#include <vector>

namespace lookout {

// The root of i's set, halving the path on the way (each visited node then points at its
// grandparent), so that repeated finds stay short.
inline int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace lookout
