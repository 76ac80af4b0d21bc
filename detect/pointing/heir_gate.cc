#include "detect/pointing/heir_gate.h"

#include <algorithm>

namespace lookout::pointing {

void HeirGate::Update(double t, const std::vector<grid::Track>& tracks,
                      const std::vector<int>& previous_candidates,
                      const std::function<std::optional<Sample>(int)>& last_measured) {
  if (gate_m_ <= 0) return;
  for (const int id : previous_candidates) {
    const auto it = std::find_if(tracks.begin(), tracks.end(),
                                 [&](const grid::Track& tr) { return tr.id == id; });
    const bool measured = it != tracks.end() && t - it->last_measurement <= max_coast_s_;
    if (measured) continue;
    if (const auto last = last_measured(id)) lost_[id] = *last;
  }
  std::erase_if(lost_, [&](const auto& kv) { return t - kv.second.t > 1.0; });
  for (const grid::Track& tr : tracks) {
    if (!tr.confirmed || heirs_.count(tr.id) || t - tr.last_measurement > max_coast_s_) continue;
    for (const auto& [id, last] : lost_)
      if (tr.id > id && (tr.position - last.position).norm() <= gate_m_) {
        heirs_.insert(tr.id);
        break;
      }
  }
  std::erase_if(heirs_, [&](int id) {
    return std::none_of(tracks.begin(), tracks.end(), [&](const grid::Track& tr) { return tr.id == id; });
  });
}

}  // namespace lookout::pointing
