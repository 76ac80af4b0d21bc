// Union-find over the indices 0..n-1 of a vector: parent[i] == i marks a root. Used where
// points or cells closer than a distance are joined by single linkage (the moving-object
// detector's clusters, the track scorer's grouped truths, the truth-speed estimate's groups).
#pragma once

#include <numeric>
#include <vector>

namespace lookout {

// The root of i's set, halving the path on the way (each visited node then points at its
// grandparent), so that repeated finds stay short.
inline int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Single linkage over 0..n-1 by one pass over every pair (for a scan's few labels): i and j
// are joined when near(i, j). Returns each index's root; equal roots mark one group.
template <class Near>
std::vector<int> SingleLinkageRoots(int n, Near near) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (near(i, j)) parent[FindRoot(parent, i)] = FindRoot(parent, j);
  for (int i = 0; i < n; ++i) parent[i] = FindRoot(parent, i);
  return parent;
}

}  // namespace lookout
