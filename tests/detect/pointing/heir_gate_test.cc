#include "detect/pointing/heir_gate.h"

#include <gtest/gtest.h>

namespace lookout::pointing {
namespace {

grid::Track Measured(int id, double t, Eigen::Vector2d p) {
  grid::Track tr;
  tr.id = id;
  tr.position = p;
  tr.last_measurement = tr.last_update = t;
  tr.confirmed = tr.measured = true;
  return tr;
}

// Walker 1 (a candidate) is lost at (2, 0); track 5, born on its spot, is its heir;
// track 6, born 2 m away, is not; track 0 (older than the lost one) never is.
TEST(HeirGateTest, ATrackBornWhereACandidateWasLostIsItsHeir) {
  HeirGate gate(0.5, 0.05);
  const auto last = [](int id) -> std::optional<HeirGate::Sample> {
    if (id == 1) return HeirGate::Sample{1.0, {2.0, 0.0}};
    return std::nullopt;
  };
  // Cycle at t = 1: walker 1 measured, no heir.
  gate.Update(1.0, {Measured(1, 1.0, {2, 0})}, {}, last);
  EXPECT_FALSE(gate.IsHeir(1));
  // t = 1.2: walker 1 gone; new tracks.
  const std::vector<grid::Track> tracks = {Measured(0, 1.2, {2.1, 0}), Measured(5, 1.2, {2.2, 0.1}),
                                           Measured(6, 1.2, {4.0, 0})};
  gate.Update(1.2, tracks, {1}, last);
  EXPECT_TRUE(gate.IsHeir(5));
  EXPECT_FALSE(gate.IsHeir(6));
  EXPECT_FALSE(gate.IsHeir(0));
  // The heir stays one while it lives, and is forgotten with its track.
  gate.Update(1.3, tracks, {5}, last);
  EXPECT_TRUE(gate.IsHeir(5));
  gate.Update(1.4, {Measured(6, 1.4, {4.0, 0})}, {}, last);
  EXPECT_FALSE(gate.IsHeir(5));
}

// The lost walker is remembered for 1 s; a track born later inherits nothing.
TEST(HeirGateTest, LostCandidatesAreForgottenAfterASecondAndTheGateCanBeOff) {
  const auto last = [](int id) -> std::optional<HeirGate::Sample> {
    return HeirGate::Sample{1.0, {2.0, 0.0}};
  };
  HeirGate gate(0.5, 0.05);
  gate.Update(1.1, {}, {1}, last);
  gate.Update(2.2, {Measured(5, 2.2, {2.0, 0})}, {}, last);
  EXPECT_FALSE(gate.IsHeir(5));
  HeirGate off(0.0, 0.05);
  off.Update(1.1, {}, {1}, last);
  off.Update(1.2, {Measured(5, 1.2, {2.0, 0})}, {}, last);
  EXPECT_FALSE(off.IsHeir(5));
}

}  // namespace
}  // namespace lookout::pointing
