// Helpers of the instrument tests (PTU and laser emulators, the SCIP protocol): a clock the
// test moves by hand, and a reply block split into lines.
#pragma once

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

// The lines of a reply block as a reader sees them: split at LF, no terminators.
inline std::vector<std::string> Lines(const std::string& block) {
  std::vector<std::string> out;
  std::istringstream in(block);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace lookout::devices
