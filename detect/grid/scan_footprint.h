// The free-space footprint of one scan inserted into the occupancy grid: the Bresenham
// rays it walked (origin cell and, per beam, the ray's end cell and how many of its cells
// were observed free), indexed by direction so that "did this scan observe cell c free?"
// is answered from a few candidate rays instead of from per-cell storage.
//
// This is what lets the grid keep the J-scan counters of SPEC §3 exact without writing a
// free history into every cell a ray crosses (1.6 million cells per scan on the paper's
// map): the grid keeps the last J footprints and asks them, only for the cells the
// moving-object detector looks at (occupancy_grid.h).
//
// A ray from origin s to end e (cell indices) visits, in order, the first `n` cells of
// bresenham.h's TraceLine(s, e); ObservedFree(c) is true iff c is one of the visited cells
// of some ray. The test is exact (integer arithmetic, the closed form of TraceLine's
// steps), so it agrees with walking the rays cell by cell (tests/detect/grid).
// Thread safety: const members may run concurrently; Reset/AddRay/Finish are exclusive.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "detect/grid/cell_index.h"

namespace lookout::grid {

class ScanFootprint {
 public:
  // Starts an empty footprint for rays from `origin` (a scan that observed nothing is
  // an empty footprint).
  void Reset(CellIndex origin);
  // A ray to `end` whose first `visited` cells (origin included) were observed free;
  // visited = 0 adds nothing.
  void AddRay(CellIndex end, int visited);
  // Builds the direction index; call after the last AddRay, before ObservedFree.
  void Finish();

  bool ObservedFree(CellIndex c) const;
  size_t Bytes() const { return rays_.capacity() * sizeof(Ray) + sizeof(bucket_) + sizeof(longest_); }

  // Whether cell c is among the first `visited` cells of TraceLine(s, e) (exposed for tests).
  static bool OnRay(CellIndex s, CellIndex e, int visited, CellIndex c);
  // The direction of (dx, dy) in radians, within 1.2e-5 of atan2 (exposed for tests).
  static float Angle(int dx, int dy);

 private:
  struct Ray {
    float angle;  // atan2 of (e - s) in cell units; rays of a single cell sort first
    int32_t ex, ey;
    int32_t visited;
  };
  static constexpr int kBuckets = 1024;
  static constexpr float kBucketWidth = (2 * 3.14159274f + 2e-3f) / kBuckets;
  static float BucketStart(int b);
  static float BucketPosition(float angle);
  size_t FirstAtLeast(float angle) const;  // the first ray (by angle) at or after `angle`
  int32_t Longest(float lo, float hi) const;  // at least the longest ray in [lo, hi]

  CellIndex origin_{};
  bool origin_seen_ = false;  // some ray visited the origin (every ray with visited >= 1)
  std::vector<Ray> rays_;     // rays longer than the origin cell, by angle after Finish
  std::array<uint32_t, kBuckets + 1> bucket_{};  // angle buckets -> first ray
  std::array<int32_t, kBuckets + 1> longest_{};  // angle buckets -> most cells visited
};

}  // namespace lookout::grid
