#include "common/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace lookout {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

ConsoleProgress::ConsoleProgress(bool enabled)
    : enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}

ProgressCallback ConsoleProgress::Callback() {
  return [this](const Progress& p) { (*this)(p); };
}

void ConsoleProgress::operator()(const Progress& p) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (p.what != what_) {
    Finish();
    what_ = p.what;
    start_ = now;
    last_print_ = now - std::chrono::seconds(1);
    last_decile_ = -1;
  }
  const double frac = p.total > 0 ? std::min(1.0, double(p.done) / double(p.total)) : 0.0;
  const bool last = p.total > 0 && p.done >= p.total;
  if (tty_) {
    if (!last && now - last_print_ < std::chrono::milliseconds(200)) return;
  } else {
    const int decile = int(frac * 10);
    if (!last && decile == last_decile_) return;
    last_decile_ = decile;
  }
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string eta = "?";
  if (p.done > 0 && p.total > 0) eta = FormatDuration(elapsed / p.done * (p.total - p.done));
  char bar[23] = "[                    ]";
  for (int i = 0; i < int(frac * 20); ++i) bar[1 + i] = '#';
  if (p.total > 0)
    std::fprintf(stderr, "%s%s  %s %3d%%  %lld/%lld  elapsed %s  ETA %s%s", tty_ ? "\r" : "",
                 what_.c_str(), bar, int(frac * 100), (long long)p.done, (long long)p.total,
                 FormatDuration(elapsed).c_str(), eta.c_str(), tty_ ? "\033[K" : "\n");
  else
    std::fprintf(stderr, "%s%s  %lld  elapsed %s%s", tty_ ? "\r" : "", what_.c_str(),
                 (long long)p.done, FormatDuration(elapsed).c_str(), tty_ ? "\033[K" : "\n");
  line_open_ = tty_;
  std::fflush(stderr);
}

void ConsoleProgress::Finish() {
  if (line_open_) std::fputc('\n', stderr);
  line_open_ = false;
}

}  // namespace lookout
