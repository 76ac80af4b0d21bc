// Wall-clock timing for benchmarks (steady_clock, never clock()).
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

namespace lookout {

struct TimingStats {
  double median_s = 0;
  double min_s = 0;
  double max_s = 0;
  int runs = 0;
};

// Runs `fn` once untimed (warm-up), then `runs` times; returns the spread.
inline TimingStats TimeRuns(const std::function<void()>& fn, int runs) {
  fn();
  std::vector<double> t;
  t.reserve(runs);
  for (int i = 0; i < runs; ++i) {
    const auto a = std::chrono::steady_clock::now();
    fn();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  TimingStats s;
  s.runs = runs;
  if (!t.empty()) {
    s.median_s = t[t.size() / 2];
    s.min_s = t.front();
    s.max_s = t.back();
  }
  return s;
}

}  // namespace lookout
