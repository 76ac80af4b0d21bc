#include "common/pose2d.h"

#include <gtest/gtest.h>

#include <random>

namespace lookout {

TEST(Pose2DTest, InverseRoundTripsWithEq1) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10), a(-M_PI, M_PI);
  for (int i = 0; i < 200; ++i) {
    const Pose2D pose{u(rng), u(rng), a(rng)};
    const Eigen::Vector2d p(u(rng), u(rng));
    const Eigen::Vector2d back = pose.ToLocal(pose.ToParent(p));
    EXPECT_NEAR(back.x(), p.x(), 1e-9);
    EXPECT_NEAR(back.y(), p.y(), 1e-9);
  }
}

TEST(Pose2DTest, Eq1RotatesThenTranslates) {
  const Pose2D pose{1.0, 2.0, M_PI / 2};
  const Eigen::Vector2d g = pose.ToParent({1.0, 0.0});
  EXPECT_NEAR(g.x(), 1.0, 1e-12);
  EXPECT_NEAR(g.y(), 3.0, 1e-12);
  // The paper's printed Eq. 9 (translation after rotation) would give (-2, -1) + ... here.
  const Eigen::Vector2d l = pose.ToLocal({1.0, 3.0});
  EXPECT_NEAR(l.x(), 1.0, 1e-12);
  EXPECT_NEAR(l.y(), 0.0, 1e-12);
}

TEST(Pose2DTest, ComposeWithInverseIsIdentity) {
  const Pose2D pose{3.0, -1.0, 2.5};
  const Pose2D id = pose.Compose(pose.Inverse());
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta, 0.0, 1e-12);
}

}  // namespace lookout
