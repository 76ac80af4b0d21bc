#include "detect/devices/ptu_motion_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lookout::devices {
namespace {

TEST(PtuMotionModelTest, ReachesTargetWithinSpeedLimitAndStops) {
  PtuMotionModel m({-3000, 3000, 1000, 2000});
  m.SetTarget(2000);
  double peak = 0, t = 0;
  while (m.moving() && t < 10) {
    m.Advance(0.01);
    t += 0.01;
    peak = std::max(peak, std::abs(m.velocity()));
  }
  EXPECT_EQ(m.position(), 2000);
  EXPECT_EQ(m.velocity(), 0);
  EXPECT_LE(peak, 1000 + 1e-9);
  EXPECT_GT(peak, 990);
  // Trapezoid: 2000/1000 + 1000/2000 = 2.5 s.
  // The 1 ms integration ends the braking ramp a few sub-steps early (within 2 %).
  EXPECT_NEAR(t, PtuMotionModel::TravelTime(2000, 1000, 2000), 0.05);
  EXPECT_NEAR(PtuMotionModel::TravelTime(2000, 1000, 2000), 2.5, 1e-12);
}

// A replayed log's clock starts at its recording's epoch time (~1.5e9 s): the first step
// of the unit's clock is that long, and the unit must simply be where its move ended.
TEST(PtuMotionModelTest, AnHourOrAnEpochOfTimeEndsAtRestOnTheTarget) {
  PtuMotionModel m({-3000, 3000, 1000, 2000});
  m.Advance(1.5e9);  // at rest from the start
  EXPECT_EQ(m.position(), 0);
  m.SetTarget(2000);
  m.Advance(1.5e9);
  EXPECT_EQ(m.position(), 2000);
  EXPECT_EQ(m.velocity(), 0);
  EXPECT_FALSE(m.moving());
  m.SetTarget(-500);
  m.Advance(3600);
  EXPECT_EQ(m.position(), -500);
}

TEST(PtuMotionModelTest, TimeToPassMatchesTheMotionOnTheWay) {
  // Long (cruising) and short (triangular) moves, with and without a base speed: the time
  // at which the model passes a point agrees with TimeToPass; the ends are 0 and TravelTime.
  for (double base : {0.0, 500.0}) {
    for (double distance : {2000.0, 150.0}) {
      EXPECT_EQ(PtuMotionModel::TimeToPass(distance, 0, 1000, 2000, base), 0);
      EXPECT_NEAR(PtuMotionModel::TimeToPass(distance, distance, 1000, 2000, base),
                  PtuMotionModel::TravelTime(distance, 1000, 2000, base), 1e-12);
      EXPECT_NEAR(PtuMotionModel::TimeToPass(-distance, -distance / 2, 1000, 2000, base),
                  PtuMotionModel::TravelTime(distance, 1000, 2000, base) / 2, 1e-9);  // symmetry
      PtuMotionModel m({-3000, 3000, 1000, 2000, base});
      m.SetTarget(distance);
      double t = 0;
      std::vector<double> marks = {0.1 * distance, 0.3 * distance, 0.6 * distance, 0.9 * distance};
      size_t next = 0;
      while (m.moving() && t < 10 && next < marks.size()) {
        m.Advance(0.001);
        t += 0.001;
        while (next < marks.size() && m.position() >= marks[next]) {
          EXPECT_NEAR(t, PtuMotionModel::TimeToPass(distance, marks[next], 1000, 2000, base), 0.01)
              << "distance " << distance << " base " << base << " at " << marks[next];
          ++next;
        }
      }
      EXPECT_EQ(next, marks.size());
    }
  }
}

TEST(PtuMotionModelTest, BaseSpeedShortensMovesAndTravelTimeMatches) {
  // Ramps from the base speed 500 to 1000 at 2000 steps/s^2: 0.25 s and 187.5 steps each.
  EXPECT_NEAR(PtuMotionModel::TravelTime(2000, 1000, 2000, 500),
              2000.0 / 1000 + 500.0 * 500 / (2000 * 1000), 1e-12);
  EXPECT_NEAR(PtuMotionModel::TravelTime(2000, 1000, 2000, 0),
              PtuMotionModel::TravelTime(2000, 1000, 2000), 1e-12);
  // Short move: triangular from 500 to sqrt(2000*100 + 500^2) and back.
  EXPECT_NEAR(PtuMotionModel::TravelTime(100, 1000, 2000, 500),
              2 * (std::sqrt(2000.0 * 100 + 500.0 * 500) - 500) / 2000, 1e-12);
  for (double distance : {2000.0, 100.0}) {
    PtuMotionModel m({-3000, 3000, 1000, 2000, 500});
    m.SetTarget(distance);
    double t = 0;
    while (m.moving() && t < 10) { m.Advance(0.002); t += 0.002; }
    EXPECT_EQ(m.position(), distance);
    EXPECT_NEAR(t, PtuMotionModel::TravelTime(distance, 1000, 2000, 500), 0.02) << distance;
    EXPECT_LT(t, PtuMotionModel::TravelTime(distance, 1000, 2000)) << distance;
  }
}

TEST(PtuMotionModelTest, BaseSpeedMakesReversalFaster) {
  // Cruising at 1000 steps/s, reverse: braking only down to the base speed, then turning
  // round at once (PTU-D46 manual 4.4.5), so the overshoot is (v^2 - b^2) / 2a.
  for (double base : {0.0, 600.0}) {
    PtuMotionModel m({-3000, 3000, 1000, 2000, base});
    m.SetTarget(3000);
    m.Advance(1.0);
    const double at = m.position();
    m.SetTarget(-3000);
    double furthest = at;
    for (int i = 0; i < 2000; ++i) {
      m.Advance(0.001);
      furthest = std::max(furthest, m.position());
    }
    EXPECT_NEAR(furthest - at, (1000.0 * 1000 - base * base) / (2 * 2000), 3.0) << base;
  }
}

TEST(PtuMotionModelTest, ShortMoveIsTriangular) {
  EXPECT_NEAR(PtuMotionModel::TravelTime(100, 1000, 2000), 2 * std::sqrt(100.0 / 2000), 1e-12);
  PtuMotionModel m({-3000, 3000, 1000, 2000});
  m.SetTarget(-100);
  double t = 0;
  while (m.moving() && t < 5) { m.Advance(0.005); t += 0.005; }
  EXPECT_EQ(m.position(), -100);
  EXPECT_NEAR(t, 2 * std::sqrt(100.0 / 2000), 0.02);
}

TEST(PtuMotionModelTest, TargetsAreClampedAndReversalHasNoOvershootPastLimits) {
  PtuMotionModel m({-500, 500, 1000, 2000});
  m.SetTarget(9999);
  EXPECT_EQ(m.target(), 500);
  m.Advance(0.3);
  const double mid = m.position();
  EXPECT_GT(mid, 0);
  m.SetTarget(-500);  // reverse while moving
  for (int i = 0; i < 400 && m.moving(); ++i) {
    m.Advance(0.01);
    EXPECT_GE(m.position(), -500);
    EXPECT_LE(m.position(), 500);
  }
  EXPECT_EQ(m.position(), -500);
}

TEST(PtuMotionModelTest, HaltStopsWithinBrakingDistance) {
  PtuMotionModel m({-3000, 3000, 1000, 2000});
  m.SetTarget(3000);
  m.Advance(1.0);  // cruising at 1000 steps/s
  const double at = m.position();
  m.Halt();
  for (int i = 0; i < 200 && m.moving(); ++i) m.Advance(0.01);
  EXPECT_FALSE(m.moving());
  EXPECT_NEAR(m.position() - at, 1000.0 * 1000 / (2 * 2000), 2);
}

TEST(PtuMotionModelTest, ValidateNamesTheField) {
  PtuAxisOptions o;
  o.speed = 0;
  try {
    o.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("speed"), std::string::npos);
  }
}

}  // namespace
}  // namespace lookout::devices
