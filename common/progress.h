// Progress reporting. Library code reports through a ProgressCallback and never prints;
// tools turn the reports into a console line with rate and ETA (ConsoleProgress).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace lookout {

struct Progress {
  std::string what;      // e.g. "stage 3: mining negatives"
  int64_t done = 0;      // units finished
  int64_t total = 0;     // units expected; 0 when unknown
};

using ProgressCallback = std::function<void(const Progress&)>;

// Prints "what  [#####.....]  42%  1234/2900  ETA 0:13" to stderr, at most ~5 times a
// second on a terminal and every 10 % otherwise (so CI logs stay short). The ETA is the
// elapsed time per unit since the current `what` began, times the units left.
// Not thread-safe: call from one thread (TBB code reports from the caller's thread).
class ConsoleProgress {
 public:
  explicit ConsoleProgress(bool enabled = true);
  void operator()(const Progress& p);
  void Finish();  // ends the current line
  ProgressCallback Callback();

 private:
  bool enabled_;
  bool tty_;
  std::string what_;
  std::chrono::steady_clock::time_point start_, last_print_;
  int last_decile_ = -1;
  bool line_open_ = false;
};

// "1:02:03" or "2:03"
std::string FormatDuration(double seconds);

}  // namespace lookout
