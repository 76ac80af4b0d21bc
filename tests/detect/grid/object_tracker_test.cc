#include "detect/grid/object_tracker.h"

#include <gtest/gtest.h>

#include <random>

namespace lookout::grid {
namespace {

TEST(ObjectTrackerTest, EstimatesConstantVelocityAndKeepsId) {
  ObjectTracker tracker;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.03);
  const Eigen::Vector2d v(1.2, -0.5);
  for (int k = 0; k < 80; ++k) {
    const double t = k * 0.025;
    const Eigen::Vector2d p = Eigen::Vector2d(2, 1) + v * t + Eigen::Vector2d(noise(rng), noise(rng));
    tracker.Update(t, {p});
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const Track& tr = tracker.tracks()[0];
  EXPECT_EQ(tr.id, 1);
  EXPECT_TRUE(tr.confirmed);
  EXPECT_EQ(tr.hits, 80);
  EXPECT_NEAR(tr.velocity.x(), v.x(), 0.15);
  EXPECT_NEAR(tr.velocity.y(), v.y(), 0.15);
  // Prediction 0.5 s ahead lands near the true future position.
  const Track ahead = tracker.Predict(tr, 1.975 + 0.5);
  const Eigen::Vector2d truth = Eigen::Vector2d(2, 1) + v * (1.975 + 0.5);
  EXPECT_LT((ahead.position - truth).norm(), 0.12);
  EXPECT_GT(ahead.covariance(0, 0), tr.covariance(0, 0));
}

TEST(ObjectTrackerTest, TwoCrossingWalkersKeepTheirIds) {
  ObjectTracker tracker;
  // A walks +x along y = 0, B walks -x along y = 0.6; they pass each other at t = 1.
  int id_a = -1, id_b = -1;
  for (int k = 0; k <= 80; ++k) {
    const double t = k * 0.025;
    const Eigen::Vector2d a(-1 + 1.0 * t, 0), b(1 - 1.0 * t, 0.6);
    const auto& tracks = tracker.Update(t, {a, b});
    ASSERT_EQ(tracks.size(), 2u) << "t = " << t;
    for (const Track& tr : tracks) {
      if (tr.measurement_index == 0) {
        if (id_a < 0) id_a = tr.id;
        EXPECT_EQ(tr.id, id_a) << "t = " << t;
      } else {
        if (id_b < 0) id_b = tr.id;
        EXPECT_EQ(tr.id, id_b) << "t = " << t;
      }
    }
  }
  EXPECT_NE(id_a, id_b);
}

TEST(ObjectTrackerTest, CoastsThroughShortOcclusionAndDropsAfterLongOne) {
  ObjectTrackerOptions o;
  o.max_coast_s = 0.5;
  ObjectTracker tracker(o);
  double t = 0;
  auto at = [](double t) { return Eigen::Vector2d(1.0 * t, 0); };
  for (; t < 1.0; t += 0.025) tracker.Update(t, {at(t)});
  const int id = tracker.tracks().at(0).id;
  // 0.3 s occlusion: the track coasts on its prediction...
  for (double u = t; u < t + 0.3; u += 0.025) {
    tracker.Update(u, {});
    ASSERT_EQ(tracker.tracks().size(), 1u);
    EXPECT_FALSE(tracker.tracks()[0].measured);
    EXPECT_NEAR(tracker.tracks()[0].position.x(), at(u).x(), 0.1);
  }
  t += 0.3;
  // ...and picks the walker up again under the same id.
  tracker.Update(t, {at(t)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].id, id);
  EXPECT_TRUE(tracker.tracks()[0].measured);
  // A longer absence ends the track; the walker then gets a new id.
  for (double u = t; u < t + 0.6; u += 0.025) tracker.Update(u, {});
  EXPECT_TRUE(tracker.tracks().empty());
  tracker.Update(t + 0.7, {at(t + 0.7)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_NE(tracker.tracks()[0].id, id);
}

TEST(ObjectTrackerTest, TentativeClutterIsDroppedAfterOneMiss) {
  ObjectTracker tracker;
  tracker.Update(0, {{5, 5}});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_FALSE(tracker.tracks()[0].confirmed);
  tracker.Update(0.025, {});
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(ObjectTrackerTest, FarMeasurementStartsNewTrack) {
  ObjectTracker tracker;
  for (int k = 0; k < 5; ++k) tracker.Update(k * 0.025, {{0, 0}});
  tracker.Update(0.125, {{0, 0}, {3, 0}});
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].id, 1);
  EXPECT_EQ(tracker.tracks()[1].id, 2);
  EXPECT_FALSE(tracker.tracks()[1].confirmed);
}

// A slow scanner on a moving robot (1.5 Hz): a ghost's tentative track is born on one piece
// of clutter, takes the next one 0.7 m away (inside the gate) and then stays there. Measured
// from where it was born, that jump makes it "moving"; measured from its third measurement
// (moving_origin_hit), it is not. A walker at 1 m/s is moving either way.
TEST(ObjectTrackerTest, MotionFromTheOriginHitIgnoresAJumpAtBirth) {
  const auto moving_after = [](int origin_hit, bool walker) {
    ObjectTrackerOptions o;
    o.moving_origin_hit = origin_hit;
    ObjectTracker tracker(o);
    bool moving = false;
    for (int k = 0; k < 10; ++k) {
      const double t = k / 1.5;
      const Eigen::Vector2d p = walker ? Eigen::Vector2d(t * 1.0, 0.0) : Eigen::Vector2d(k == 0 ? 0.0 : 0.7, 0.0);
      const auto& tracks = tracker.Update(t, {p});
      EXPECT_EQ(tracks.size(), 1u);
      if (!tracks.empty()) moving = tracks[0].moving;
    }
    return moving;
  };
  EXPECT_TRUE(moving_after(1, false));   // the jump passes the test ...
  EXPECT_FALSE(moving_after(3, false));  // ... not from the third measurement on
  EXPECT_TRUE(moving_after(1, true));
  EXPECT_TRUE(moving_after(3, true));
  ObjectTrackerOptions bad;
  bad.moving_origin_hit = 0;
  EXPECT_THROW(ObjectTracker{bad}, std::invalid_argument);
}

TEST(ObjectTrackerTest, ValidateNamesTheField) {
  ObjectTrackerOptions o;
  o.gate_m = -1;
  try {
    ObjectTracker t(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    // The one form of every options struct's message (common/invalid_option.h).
    EXPECT_STREQ(e.what(), "ObjectTrackerOptions.gate_m = -1: must be > 0");
  }
}

}  // namespace
}  // namespace lookout::grid
