// The heir gate of the target choice (RuntimeOptions::target_heir_gate_m): a candidate
// target of the last cycle that is not measured now is a lost walker for a while (1 s,
// the tracker's coasting time); a confirmed, measured track born since (a higher id)
// within gate_m of where the lost one was last measured is its heir: the tracker started a
// new track on the same walker (turning round, Eq. 3 loses it for a moment), which need not
// prove again that it walks. It owns this one horizon of "a person we lost"
// (docs/ARCHITECTURE.md); the tracker's coasting and the WalkerMemory are the others.
//
// Thread safety: none; owned by the runtime's thread.
#pragma once

#include <Eigen/Core>

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "detect/grid/object_tracker.h"

namespace lookout::pointing {

class HeirGate {
 public:
  // gate_m <= 0: off (no track is ever an heir). max_coast_s: a track not measured for
  // longer is not measured (RuntimeOptions::target_max_coast_s).
  HeirGate(double gate_m, double max_coast_s) : gate_m_(gate_m), max_coast_s_(max_coast_s) {}

  struct Sample {
    double t = 0;
    Eigen::Vector2d position{0, 0};
  };
  // One cycle at time t: `tracks` are the tracker's, `previous_candidates` the ids of the
  // last cycle's candidate targets, `last_measured(id)` a track's last measured position
  // and time (none when never measured).
  void Update(double t, const std::vector<grid::Track>& tracks,
              const std::vector<int>& previous_candidates,
              const std::function<std::optional<Sample>(int)>& last_measured);

  bool IsHeir(int id) const { return heirs_.count(id) > 0; }

 private:
  double gate_m_;
  double max_coast_s_;
  std::map<int, Sample> lost_;  // candidates that stopped being measured: last measurement
  std::set<int> heirs_;         // tracks born on a lost candidate: known walkers
};

}  // namespace lookout::pointing
