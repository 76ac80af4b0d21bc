// Helpers of the instrument tests (PTU and laser emulators, the SCIP protocol): a clock the
// test moves by hand, and a reply block split into lines.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace lookout::devices {

// For the emulators' injectable clocks (PtuEmulator, HokuyoEmulator): set *now, and fn()
// is what the emulator reads.
struct ManualClock {
  std::shared_ptr<double> now = std::make_shared<double>(0);
  std::function<double()> fn() const {
    auto n = now;
    return [n] { return *n; };
  }
};

// Real (steady) time plus an offset the test moves forward, e.g. into and out of a
// scheduled fault, while the emulator's thread keeps its pace. Thread-safe.
struct JumpClock {
  std::shared_ptr<std::atomic<double>> offset = std::make_shared<std::atomic<double>>(0);
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  std::function<double()> fn() const {
    auto o = offset;
    auto start = t0;
    return [o, start] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() + o->load();
    };
  }
  // Moves the clock so that it reads `t` now.
  void JumpTo(double t) const {
    offset->store(t - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
};

// The lines of a reply block as a reader sees them: split at LF, no terminators.
inline std::vector<std::string> Lines(const std::string& block) {
  std::vector<std::string> out;
  std::istringstream in(block);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace lookout::devices
