#include "detect/pointing/walker_memory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace lookout::pointing {
namespace {

constexpr double kDeg = M_PI / 180;

grid::Track Measured(int id, const Eigen::Vector2d& p, const Eigen::Vector2d& v) {
  grid::Track t;
  t.id = id;
  t.position = p;
  t.velocity = v;
  t.confirmed = true;
  t.measured = true;
  return t;
}

Eigen::Vector2d AtBearing(double range, double bearing_deg) {
  return {range * std::cos(bearing_deg * kDeg), range * std::sin(bearing_deg * kDeg)};
}

}  // namespace

// A walker heading into the blind sector behind the robot (the view is 270 deg: the edges
// are at +-135 deg) is remembered, predicted at its velocity, and handed over to the new
// track found near the prediction.
TEST(WalkerMemoryTest, RemembersAWalkerLostAtTheEdgeAndHandsItOver) {
  WalkerMemory m;
  const Pose2D robot;
  const Eigen::Vector2d v(-1, 0);  // walking away behind the robot
  const Eigen::Vector2d p0 = AtBearing(4, -132);
  m.Update(0.0, robot, {Measured(7, p0, v)}, {{7, v}});
  EXPECT_TRUE(m.entries().empty());  // measured: nothing to remember
  m.Update(0.025, robot, {Measured(7, p0 + 0.025 * v, v)}, {{7, v}});
  // The tracker coasts it (not measured): lost at -132 deg, within 10 deg of the edge.
  grid::Track coasting = Measured(7, p0 + 0.05 * v, v);
  coasting.measured = false;
  m.Update(0.05, robot, {coasting}, {});
  ASSERT_EQ(m.entries().size(), 1u);
  const RememberedWalker& e = m.entries().front();
  EXPECT_EQ(e.id, 7);
  EXPECT_NEAR(e.lost_t, 0.025, 1e-12);
  EXPECT_NEAR((e.At(2.025) - (p0 + 2.025 * v)).norm(), 0, 1e-9);  // constant velocity
  const grid::Track as_track = e.AsTrack(1.0);
  EXPECT_NEAR((as_track.position - e.At(1.0)).norm(), 0, 1e-12);
  EXPECT_TRUE(as_track.confirmed);
  // Dropped by the tracker; 3 s later a new track (id 9 > 7) appears 0.4 m from the
  // prediction: it is the walker (adopted), the entry goes.
  m.Update(1.0, robot, {}, {});
  ASSERT_EQ(m.entries().size(), 1u);
  m.Update(3.0, robot, {Measured(9, e.At(3.0) + Eigen::Vector2d(0, 0.4), v)}, {});
  EXPECT_TRUE(m.entries().empty());
  EXPECT_TRUE(m.Adopted(9));
  // The adoption lasts while the track lives.
  m.Update(3.025, robot, {}, {});
  EXPECT_FALSE(m.Adopted(9));
}

TEST(WalkerMemoryTest, OnlyWalkersLostAtTheViewsEdgeAreRemembered) {
  WalkerMemory m;
  const Pose2D robot;
  const Eigen::Vector2d v(0, 1);
  // Track 3 is lost in the middle of the view (an occlusion: the tracker's business);
  // track 4 is at the edge but was never a candidate target (not a known walker).
  m.Update(0.0, robot, {Measured(3, AtBearing(5, 30), v), Measured(4, AtBearing(5, 130), v)}, {{3, v}});
  m.Update(0.025, robot, {}, {});
  EXPECT_TRUE(m.entries().empty());
}

TEST(WalkerMemoryTest, ForgetsWhenRemeasuredAfterHoldAndWhenThePredictionIsNotConfirmed) {
  WalkerMemoryOptions o;
  o.hold_s = 5;
  o.reappear_grace_s = 0.5;
  const Pose2D robot;
  const Eigen::Vector2d p0 = AtBearing(5, 133);
  {
    // The tracker bridges the gap itself: the same id measured again removes the entry.
    WalkerMemory m(o);
    m.Update(0.0, robot, {Measured(1, p0, {0, 0})}, {{1, {0, 0}}});
    m.Update(0.1, robot, {}, {});
    ASSERT_EQ(m.entries().size(), 1u);
    m.Update(0.2, robot, {Measured(1, p0, {0, 0})}, {});
    EXPECT_TRUE(m.entries().empty());
  }
  {
    // Standing just behind the edge (outside the view): kept for hold_s, then forgotten.
    WalkerMemory m(o);
    const Eigen::Vector2d behind = AtBearing(5, 137);
    m.Update(0.0, robot, {Measured(1, behind, {0, 0})}, {{1, {0, 0}}});
    m.Update(0.1, robot, {}, {});
    m.Update(4.9, robot, {}, {});
    EXPECT_EQ(m.entries().size(), 1u);
    m.Update(5.1, robot, {}, {});
    EXPECT_TRUE(m.entries().empty());
  }
  {
    // The robot turns so that the prediction is well inside the view, and no track comes:
    // forgotten after reappear_grace_s; a new track far from the prediction is not adopted.
    WalkerMemory m(o);
    const Eigen::Vector2d behind = AtBearing(5, 137);
    m.Update(0.0, robot, {Measured(1, behind, {0, 0})}, {{1, {0, 0}}});
    m.Update(0.1, robot, {}, {});
    const Pose2D turned{0, 0, 90 * kDeg};  // the walker is now at +47 deg
    EXPECT_TRUE(m.InLaserView(turned, behind));
    m.Update(1.0, turned, {Measured(5, AtBearing(5, -20), {0, 0})}, {});
    EXPECT_EQ(m.entries().size(), 1u);
    EXPECT_FALSE(m.Adopted(5));
    m.Update(1.4, turned, {}, {});
    EXPECT_EQ(m.entries().size(), 1u);
    m.Update(1.6, turned, {}, {});
    EXPECT_TRUE(m.entries().empty());
  }
}

TEST(WalkerMemoryTest, APersonIsInTheLaserViewWhenItsBodyIsInsideTheEdge) {
  const WalkerMemory m;
  const Pose2D robot;
  // At 5 m, 0.15 m is 1.7 deg: the edge at 135 deg counts from 133.3 deg.
  EXPECT_TRUE(m.InLaserView(robot, AtBearing(5, 133)));
  EXPECT_FALSE(m.InLaserView(robot, AtBearing(5, 134)));
  EXPECT_FALSE(m.InLaserView(robot, AtBearing(5, -134)));
  EXPECT_FALSE(m.InLaserView(robot, AtBearing(5, 180)));
  EXPECT_TRUE(m.InLaserView(robot, AtBearing(5, 0)));
}

TEST(WalkerMemoryTest, ValidateNamesTheField) {
  WalkerMemoryOptions o;
  o.match_gate_m = 0;
  try {
    WalkerMemory m(o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("match_gate_m"), std::string::npos);
  }
}

}  // namespace lookout::pointing
