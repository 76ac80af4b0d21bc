// ScanFootprint: the closed-form ray test must agree with walking the rays cell by cell
// (bresenham.h's TraceLine), for every direction and length, and ObservedFree must find
// exactly the cells of a whole scan's rays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "detect/grid/bresenham.h"
#include "detect/grid/scan_footprint.h"

namespace lookout::grid {
namespace {

TEST(ScanFootprintTest, OnRayMatchesTraceLineForEveryEndAndLength) {
  const CellIndex s{3, -2};
  int mismatches = 0, cells_on = 0;
  for (int ex = -20; ex <= 20; ++ex)
    for (int ey = -20; ey <= 20; ++ey) {
      const CellIndex e{s.x + ex, s.y + ey};
      std::vector<CellIndex> line;
      TraceLine(s.x, s.y, e.x, e.y, [&](int x, int y) {
        line.push_back({x, y});
        return true;
      });
      // Every prefix length the grid uses: hit rays stop before the end, others include it.
      for (int visited : {0, 1, static_cast<int>(line.size()) / 2,
                          static_cast<int>(line.size()) - 1, static_cast<int>(line.size())}) {
        std::set<std::pair<int, int>> on;
        for (int k = 0; k < visited; ++k) on.insert({line[k].x, line[k].y});
        for (int x = s.x - 24; x <= s.x + 24; ++x)
          for (int y = s.y - 24; y <= s.y + 24; ++y) {
            const bool want = on.count({x, y}) > 0;
            cells_on += want;
            mismatches += want != ScanFootprint::OnRay(s, e, visited, {x, y});
          }
      }
    }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(cells_on, 10000);
}

TEST(ScanFootprintTest, AngleIsWithinItsBoundOfAtan2) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(-9000, 9000);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const int dx = u(rng), dy = u(rng);
    if (dx == 0 && dy == 0) continue;
    double e = std::abs(ScanFootprint::Angle(dx, dy) - std::atan2(double(dy), double(dx)));
    worst = std::max(worst, std::min(e, std::abs(e - 2 * M_PI)));
  }
  EXPECT_LT(worst, 1.2e-5);
}

TEST(ScanFootprintTest, ObservedFreeIsExactlyTheCellsOfTheRays) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> len(0, 60);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4);
  const CellIndex s{100, 80};
  for (int trial = 0; trial < 4; ++trial) {
    ScanFootprint f;
    f.Reset(s);
    std::set<std::pair<int, int>> on;
    // A laser-like fan (270 degrees, 0.25-degree beams) plus a few random rays.
    for (int b = 0; b < 1081 + 40; ++b) {
      const double a = b < 1081 ? -2.356 + b * 0.004363 + trial : jitter(rng) * 16;
      const int r = len(rng);
      const CellIndex e{s.x + static_cast<int>(std::lround(r * std::cos(a))),
                        s.y + static_cast<int>(std::lround(r * std::sin(a)))};
      const int full = std::max(std::abs(e.x - s.x), std::abs(e.y - s.y)) + 1;
      const int visited = b % 3 == 0 ? full : full - 1;  // no-return vs hit rays
      f.AddRay(e, visited);
      int k = 0;
      TraceLine(s.x, s.y, e.x, e.y, [&](int x, int y) {
        if (k++ >= visited) return false;
        on.insert({x, y});
        return true;
      });
    }
    f.Finish();
    int mismatches = 0;
    for (int x = s.x - 64; x <= s.x + 64; ++x)
      for (int y = s.y - 64; y <= s.y + 64; ++y)
        mismatches += (on.count({x, y}) > 0) != f.ObservedFree({x, y});
    EXPECT_EQ(mismatches, 0) << "trial " << trial;
    EXPECT_GT(on.size(), 3000u);
  }
  ScanFootprint empty;
  empty.Reset(s);
  empty.Finish();
  EXPECT_FALSE(empty.ObservedFree(s));
}

}  // namespace
}  // namespace lookout::grid
