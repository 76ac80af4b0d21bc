#include "detect/grid/moving_object_detector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace lookout::grid {
namespace {

// A 180-degree scan (721 beams of 0.25 deg) of a wall at x = 9 and leg discs (r 0.06 m).
// Beams with angles in [blind_from, blind_to) that miss the legs are invalid (NaN).
template <size_t kLegs>
LaserScan ScanOfLegs(const Eigen::Vector2d (&legs)[kLegs], std::mt19937& rng, double blind_from,
                     double blind_to) {
  std::normal_distribution<double> noise(0.0, 0.005);
  LaserScan s;
  s.start_angle = -M_PI / 2;
  s.angle_increment = M_PI / 720;
  s.max_range = 30;
  for (int i = 0; i < 721; ++i) {
    const double a = s.Angle(i);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double r = d.x() > 1e-6 ? 9.0 / d.x() : std::numeric_limits<double>::infinity();
    for (const auto& c : legs) {
      const double b = -c.dot(d), q = c.squaredNorm() - 0.06 * 0.06, disc = b * b - q;
      if (disc >= 0 && -b - std::sqrt(disc) > 0) r = std::min(r, -b - std::sqrt(disc));
    }
    const bool leg = r < 8.0;
    if (!leg && a >= blind_from && a < blind_to) r = std::numeric_limits<double>::quiet_NaN();
    s.ranges.push_back(static_cast<float>(r > 29 ? std::numeric_limits<double>::infinity() : r + noise(rng)));
  }
  return s;
}

// A laser at the origin looking along +x (721 beams of 0.25 deg over 180 deg, as a
// UTM-30LX), a wall at x = 9 and two leg discs (radius 0.06 m, 0.2 m apart) walking along
// y at x = 5 and 1.2 m/s, 40 Hz. (The fixture used to have 361 beams of 0.25 deg, i.e. only
// -90..0 deg, so the walker left the field of view after y = 0: the "28 of 72 scans".)
LaserScan WalkerScan(double t, std::mt19937& rng, Eigen::Vector2d* body) {
  *body = Eigen::Vector2d(5.0, -1.5 + 1.2 * t);
  const Eigen::Vector2d legs[2] = {*body + Eigen::Vector2d(0.1, 0), *body - Eigen::Vector2d(0.1, 0)};
  return ScanOfLegs(legs, rng, 0, 0);
}

// Two leg discs side by side (0.2 m apart along y) around `body`.
// Beams with angles in [blind_from, blind_to) that miss the legs are invalid (NaN): that
// sector's free space is never observed, so a leg entering it has sigma = 0 (no Eq. 3).
LaserScan LegsScan(const Eigen::Vector2d& body, std::mt19937& rng, double blind_from = 0,
                   double blind_to = 0) {
  const Eigen::Vector2d legs[2] = {body + Eigen::Vector2d(0, 0.1), body - Eigen::Vector2d(0, 0.1)};
  return ScanOfLegs(legs, rng, blind_from, blind_to);
}

OccupancyGridOptions Grid() {
  OccupancyGridOptions o;
  o.origin_x_m = -8;
  o.origin_y_m = -8;
  o.width_m = 20;
  o.height_m = 20;
  return o;
}

// A walker crossing the field of view at x = 3 along +y (1.2 m/s, 40 Hz) from y = -1.5 into
// a sector (y 0.3..1.0 at x = 3) whose free space the laser never observed. For the scans
// with body y in [hide_from, hide_to) the laser sees nothing in the sector (the walker too is
// hidden, as when it leaves the field of view): nothing may be reported then. Returns, per
// scan with body y in [score_from, score_to] (legs inside the sector: no Eq. 3 cell), whether
// exactly one object lay within 0.25 m of the walker. `laser`: Detect with the laser position.
std::vector<bool> WalkerIntoSector(const MovingObjectOptions& m, double hide_from, double hide_to,
                                   double score_from, double score_to, bool laser) {
  OccupancyGrid grid(Grid());
  MovingObjectDetector detector(m);
  std::mt19937 rng(5);
  std::vector<bool> found;
  Eigen::Vector2d body(3.0, -1.5);
  const double from = std::atan2(0.3, 3.0), to = std::atan2(1.0, 3.0);
  for (int k = 0; k < 90; ++k) {
    body.y() += 0.03;
    LaserScan s = LegsScan(body, rng, from, to);
    const bool hidden = body.y() >= hide_from && body.y() < hide_to;
    if (hidden)
      for (int i = 0; i < static_cast<int>(s.ranges.size()); ++i)
        if (s.Angle(i) >= from && s.Angle(i) < to) s.ranges[i] = std::numeric_limits<float>::quiet_NaN();
    grid.InsertScan(s);
    const auto det = laser ? detector.Detect(grid, Eigen::Vector2d::Zero()) : detector.Detect(grid);
    if (hidden) {
      EXPECT_TRUE(det.objects.empty()) << "unseen, yet reported";
    }
    if (body.y() < score_from || body.y() > score_to) continue;
    found.push_back(det.objects.size() == 1 && (det.objects[0].centroid - body).norm() < 0.25);
  }
  return found;
}

// Into the sector, seen throughout: scored with the walker wholly inside it.
std::vector<bool> IntoBlindSector(const MovingObjectOptions& m) {
  return WalkerIntoSector(m, 0.0, 0.0, 0.5, 0.75, false);
}

// Hidden while its legs enter the sector, then seen again inside it.
std::vector<bool> ThroughAGap(const MovingObjectOptions& m) {
  return WalkerIntoSector(m, 0.47, 0.6, 0.65, 0.82, true);
}

// A fan of 9 beams 0.25 deg apart around bearing 4 deg from a laser at the origin, after
// 12 scans of it that see through (range 8 m) into `grid`.
LaserScan SeenThroughFan(OccupancyGrid& grid) {
  LaserScan s;
  s.start_angle = 4.0 * M_PI / 180;
  s.angle_increment = 0.25 * M_PI / 180;
  s.max_range = 30;
  s.ranges.assign(9, 8.0f);
  for (int k = 0; k < 12; ++k) grid.InsertScan(s);
  return s;
}

// SeenThroughFan, then one scan whose beams end at `ranges(i)`.
template <typename Ranges>
MovingDetection FanThenHits(MovingObjectDetector& detector, Ranges ranges, bool with_laser) {
  OccupancyGrid grid(Grid());
  LaserScan s = SeenThroughFan(grid);
  for (int i = 0; i < 9; ++i) s.ranges[i] = static_cast<float>(ranges(i));
  grid.InsertScan(s);
  return with_laser ? detector.Detect(grid, Eigen::Vector2d::Zero()) : detector.Detect(grid);
}

// Two walkers at x = 4 along +y, legs side by side: A at 1.0 m/s from y = -1.0, B from
// y = -2.2 at 1.4 m/s until it is 0.35 m behind A, then with A. Returns, per scan while B
// closes up from 0.45 to 0.39 m behind A (their legs within the clustering distance: one
// cluster), whether two objects were reported, each within 0.15 m of one walker. (Once B
// walks in A's footsteps its cells were occupied a moment ago: Eq. 3 no longer sees it.)
std::vector<bool> ClosingUp(const MovingObjectOptions& m) {
  OccupancyGrid grid(Grid());
  MovingObjectDetector detector(m);
  std::mt19937 rng(9);
  std::vector<bool> both;
  double ya = -1.0, yb = -2.2;
  for (int k = 0; k < 120; ++k) {
    ya += 1.0 / 40;
    yb = std::min(yb + 1.4 / 40, ya - 0.35);
    const Eigen::Vector2d a(4.0, ya), b(4.0, yb), up(0, 0.1);
    const Eigen::Vector2d legs[4] = {a + up, a - up, b + up, b - up};
    grid.InsertScan(ScanOfLegs(legs, rng, 0, 0));
    const auto det = detector.Detect(grid, Eigen::Vector2d::Zero());
    if (k < 74 || k > 80) continue;
    const auto near = [&](const Eigen::Vector2d& p) {
      for (const auto& o : det.objects)
        if ((o.centroid - p).norm() < 0.15) return true;
      return false;
    };
    both.push_back(det.objects.size() == 2 && near(a) && near(b));
  }
  return both;
}

}  // namespace

// Two walkers close enough to make one cluster stay two objects: the cluster is divided
// between the previous scan's two objects; SPEC §3's clustering alone merges them.
TEST(MovingObjectDetectorTest, WalkersSideBySideAreSplitBetweenTheirTracks) {
  const auto split = ClosingUp({});
  MovingObjectOptions off;
  off.split_min_separation_m = 0;
  const auto merged = ClosingUp(off);
  const auto count = [](const std::vector<bool>& v) { return std::count(v.begin(), v.end(), true); };
  ASSERT_EQ(split.size(), 7u);
  EXPECT_GE(count(split), 6);
  EXPECT_LE(count(merged), 2);
}

// Hits spread along the line of sight (a surface at grazing incidence: each beam ends
// further along it, in cells the other beams crossed free) are Eq. 3-moving but not a person;
// the same number of hits across the line of sight (a leg's front) is one.
TEST(MovingObjectDetectorTest, GrazingSurfaceIsNotAMovingObject) {
  MovingObjectDetector detector({});
  const auto along = [](int i) { return 4.0 + 0.1 * i; };  // 0.8 m deep, 0.17 m wide
  const auto across = [](int) { return 4.0; };
  const auto grazing = FanThenHits(detector, along, true);
  EXPECT_TRUE(grazing.objects.empty());
  EXPECT_EQ(grazing.rejected_grazing, 1);
  EXPECT_GE(grazing.eq3_moving, 3);          // the hits passed Eq. 3 ...
  EXPECT_TRUE(grazing.moving_cells.empty());  // ... and none is left moving
  detector.Reset();
  const auto leg = FanThenHits(detector, across, true);
  ASSERT_EQ(leg.objects.size(), 1u);
  EXPECT_EQ(leg.rejected_grazing, 0);
  // Without the laser position there is no line of sight: the test is skipped.
  detector.Reset();
  EXPECT_EQ(FanThenHits(detector, along, false).objects.size(), 1u);
  MovingObjectOptions off;
  off.max_depth_m = 0;
  MovingObjectDetector plain(off);
  EXPECT_EQ(FanThenHits(plain, along, true).objects.size(), 1u);
}

// The incidence of each beam on the surface fitted to its neighbours: a wall at x = 3 seen
// from the origin is met at |bearing| from its normal; a leg in front of it faces the beam.
TEST(MovingObjectDetectorTest, GrazingBeamsFollowTheIncidenceAngle) {
  LaserScan s;
  s.start_angle = -M_PI / 2;
  s.angle_increment = M_PI / 720;
  s.max_range = 80;
  const Eigen::Vector2d leg(2.0, 0.5);
  for (int i = 0; i < 721; ++i) {
    const double a = s.Angle(i);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double r = d.x() > 1e-6 ? 3.0 / d.x() : std::numeric_limits<double>::infinity();
    const double b = -leg.dot(d), disc = b * b - (leg.squaredNorm() - 0.06 * 0.06);
    if (disc >= 0) r = std::min(r, -b - std::sqrt(disc));
    s.ranges.push_back(static_cast<float>(r));
  }
  const std::vector<char> g = MovingObjectDetector::GrazingBeams(s, 75.0, 2, 8.0);
  ASSERT_EQ(g.size(), 721u);
  int leg_beams = 0;
  for (int i = 0; i < 721; ++i) {
    const double deg = std::abs(s.Angle(i)) * 180 / M_PI;
    const Eigen::Vector2d p = s.ranges[i] * Eigen::Vector2d(std::cos(s.Angle(i)), std::sin(s.Angle(i)));
    if ((p - leg).norm() < 0.07) {
      // The leg's middle beams face it (its two edge beams each side may graze).
      const double off = std::abs(std::atan2((p - leg).y(), (p - leg).x()) - std::atan2(-leg.y(), -leg.x()));
      if (off < 0.6) {
        EXPECT_FALSE(g[i]) << "leg beam " << i;
      }
      ++leg_beams;
      continue;
    }
    if (deg <= 72) {
      EXPECT_FALSE(g[i]) << "beam " << i << " at " << deg << " deg";
    }
    if (deg >= 78 && deg <= 82) {
      EXPECT_TRUE(g[i]) << "beam " << i << " at " << deg << " deg";
    }
  }
  EXPECT_GE(leg_beams, 5);
  // Off: nothing grazes.
  const std::vector<char> off = MovingObjectDetector::GrazingBeams(s, 0.0, 2, 8.0);
  EXPECT_TRUE(std::all_of(off.begin(), off.end(), [](char c) { return c == 0; }));
}

// Blob beams: the returns of a narrow run standing out in front of the returns beside it.
// A 180-degree scan (0.25 deg) of a wall at x = 10: a leg disc at 6 m is a blob; a plate
// 0.8 m wide is too wide; a post 0.1 m wide just in front of the wall (0.1 m) does not stand
// out; the wall is no blob, nor is a post hit by the scan's first beam.
TEST(MovingObjectDetectorTest, BlobBeamsAreNarrowRunsStandingOut) {
  LaserScan s;
  s.start_angle = -M_PI / 2;
  s.angle_increment = M_PI / 720;
  s.max_range = 30;
  const Eigen::Vector2d leg(6.0, -1.0);
  for (int i = 0; i < 721; ++i) {
    const double a = s.Angle(i);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double r = d.x() > 1e-6 ? 10.0 / d.x() : std::numeric_limits<double>::infinity();
    const double b = -leg.dot(d), disc = b * b - (leg.squaredNorm() - 0.06 * 0.06);
    if (disc >= 0) r = std::min(r, -b - std::sqrt(disc));
    const double y6 = 6.0 * std::tan(a), y9 = 9.9 * std::tan(a);
    if (d.x() > 0 && y6 > 0.5 && y6 < 1.3) r = 6.0 / d.x();  // the plate, 0.8 m wide
    if (d.x() > 0 && y9 > 3.0 && y9 < 3.1) r = 9.9 / d.x();  // the post on the wall
    s.ranges.push_back(static_cast<float>(r > 29 ? std::numeric_limits<double>::infinity() : r));
  }
  s.ranges[0] = 2.0f;  // a post seen by the first beam only
  const std::vector<char> blob = MovingObjectDetector::BlobBeams(s, 0.2, 0.4, 0.3);
  ASSERT_EQ(blob.size(), 721u);
  int leg_beams = 0;
  for (int i = 0; i < 721; ++i) {
    const Eigen::Vector2d p = s.ranges[i] * Eigen::Vector2d(std::cos(s.Angle(i)), std::sin(s.Angle(i)));
    const bool on_leg = (p - leg).norm() < 0.07;
    leg_beams += on_leg;
    EXPECT_EQ(blob[i] != 0, on_leg) << "beam " << i << " at " << p.transpose();
  }
  EXPECT_GE(leg_beams, 3);
  // Wider runs are blobs once the width allows them (the plate), and nothing needs to stand
  // out with a jump of 0 but the wall is still too wide.
  const std::vector<char> wide = MovingObjectDetector::BlobBeams(s, 0.2, 1.0, 0.3);
  int plate = 0;
  for (int i = 0; i < 721; ++i)
    if (wide[i] && std::abs(s.ranges[i] * std::cos(s.Angle(i)) - 6.0) < 0.01) ++plate;
  EXPECT_GE(plate, 20);
}

// Blobs (blob_min_cells): after 12 scans seeing through a fan of 9 beams (0.25 deg, to 8 m),
// beams 4 and 5 end at range r: one or two Eq. 3 cells, under min_cells (10 here, so that
// every cluster below is small). At 6 m, in front of the 8 m returns beside them, they are a
// blob: reported with the option, dropped without. At 2.5 m (under blob_min_range_m) they are
// dropped; and when beams 3 and 6 end at 6.2 m, the two returns no longer stand out (0.2 m,
// under blob_min_jump_m) and the cluster holds cells of returns of no blob: dropped.
TEST(MovingObjectDetectorTest, AFewReturnsStandingOutFarAwayAreAnObject) {
  const auto detect = [](int blob_min_cells, double r, double beside) {
    MovingObjectOptions o;
    o.min_cells = 10;
    o.blob_min_cells = blob_min_cells;
    o.blob_confirm_scans = 1;  // reported in its first scan (the default 2: below)
    MovingObjectDetector detector(o);
    OccupancyGrid grid(Grid());
    LaserScan s = SeenThroughFan(grid);
    s.ranges[4] = s.ranges[5] = static_cast<float>(r);
    if (beside > 0) s.ranges[3] = s.ranges[6] = static_cast<float>(beside);
    grid.InsertScan(s);
    return detector.Detect(grid, s);
  };
  const MovingDetection blob = detect(1, 6.0, 0);
  ASSERT_EQ(blob.objects.size(), 1u);
  EXPECT_EQ(blob.kept_as_blob, 1);
  EXPECT_LE(blob.objects[0].cells, 2);
  EXPECT_NEAR(blob.objects[0].centroid.norm(), 6.0, 0.05);
  const MovingDetection off = detect(0, 6.0, 0);
  EXPECT_TRUE(off.objects.empty());
  EXPECT_EQ(off.dropped_small, 1);
  ASSERT_LT(2.5, MovingObjectOptions{}.blob_min_range_m);
  const MovingDetection near = detect(1, 2.5, 0);
  EXPECT_TRUE(near.objects.empty());
  EXPECT_EQ(near.kept_as_blob, 0);
  const MovingDetection beside = detect(1, 6.0, 6.2);
  EXPECT_TRUE(beside.objects.empty());
  EXPECT_EQ(beside.kept_as_blob, 0);
  EXPECT_EQ(beside.dropped_small, 1);
  // blob_confirm_scans 2: the blob is reported in the second scan in a row that sees it.
  MovingObjectOptions o;
  o.min_cells = 10;
  ASSERT_EQ(o.blob_confirm_scans, 2);
  MovingObjectDetector detector(o);
  OccupancyGrid grid(Grid());
  LaserScan s = SeenThroughFan(grid);
  s.ranges[4] = s.ranges[5] = 6.0f;
  grid.InsertScan(s);
  EXPECT_TRUE(detector.Detect(grid, s).objects.empty());
  grid.InsertScan(s);
  const MovingDetection second = detector.Detect(grid, s);
  ASSERT_EQ(second.objects.size(), 1u);
  EXPECT_EQ(second.kept_as_blob, 1);
  MovingObjectOptions bad;
  bad.blob_link_m = 0;
  EXPECT_THROW(MovingObjectDetector{bad}, std::invalid_argument);
  bad = MovingObjectOptions{};
  bad.blob_min_range_m = -1;
  EXPECT_THROW(MovingObjectDetector{bad}, std::invalid_argument);
}

// Receding blobs (recede_max_m): a post stands 20 scans at 6 m in one beam of a 1-degree fan
// that sees 8 m beside it, then recedes along that beam at 2.5 cm a scan. Its new cells lay
// in its own shadow (never seen free): Eq. 3 marks none of them, so without the option it
// is never reported; with it, its returns are moving cells once the cells it left lie
// recede_min_m in front of them (and clear of the static cells where it stood).
TEST(MovingObjectDetectorTest, ARecedingBlobLeavesFreeCellsBehindIt) {
  const auto run = [](double recede_max_m) {
    MovingObjectOptions o;
    o.recede_max_m = recede_max_m;
    o.static_neighbour_radius = 1;
    o.min_support_cells = 0;  // one beam's return is all the post gives
    MovingObjectDetector detector(o);
    OccupancyGrid grid(Grid());
    LaserScan s;
    s.start_angle = 0;
    s.angle_increment = M_PI / 180;
    s.max_range = 30;
    s.ranges.assign(9, 8.0f);
    int reported = 0, receding = 0;
    for (int k = 0; k < 60; ++k) {
      const double r = k < 20 ? 6.0 : 6.0 + 0.025 * (k - 19);
      s.ranges[4] = static_cast<float>(r);
      grid.InsertScan(s);
      const MovingDetection det = detector.Detect(grid, s);
      receding += det.receding;
      const Eigen::Vector2d post = r * Eigen::Vector2d(std::cos(4 * M_PI / 180), std::sin(4 * M_PI / 180));
      for (const MovingObject& m : det.objects) {
        EXPECT_LT((m.centroid - post).norm(), 0.05) << "scan " << k;
        reported += k >= 20;
      }
      if (k < 20) {
        EXPECT_EQ(det.receding, 0) << "scan " << k;
      }
    }
    return std::pair(reported, receding);
  };
  const auto [off_reported, off_receding] = run(0);
  EXPECT_EQ(off_reported, 0);
  EXPECT_EQ(off_receding, 0);
  const auto [on_reported, on_receding] = run(0.3);
  EXPECT_GE(on_reported, 30);  // of the 40 receding scans
  EXPECT_GE(on_receding, 30);
}

// Cells hit only at grazing incidence are no Eq. 3 candidates (max_incidence_deg): hits
// stepping along the line of sight (a wall grazed) leave no moving object, the same hits
// across it (a leg's front) do; without the option (and without the line-of-sight shape
// test) the grazing hits are an object.
TEST(MovingObjectDetectorTest, CellsHitOnlyAtGrazingIncidenceAreNoCandidates) {
  const auto detect = [](double max_incidence_deg, bool along) {
    MovingObjectOptions o;
    o.max_depth_m = 0;  // the shape test would catch the grazing cluster too
    o.max_incidence_deg = max_incidence_deg;
    MovingObjectDetector detector(o);
    OccupancyGrid grid(Grid());
    LaserScan s = SeenThroughFan(grid);
    for (int i = 0; i < 9; ++i) s.ranges[i] = static_cast<float>(along ? 4.0 + 0.1 * i : 4.0);
    grid.InsertScan(s);
    return detector.Detect(grid, s);
  };
  const MovingDetection grazing = detect(75, true);
  EXPECT_TRUE(grazing.objects.empty());
  EXPECT_GE(grazing.grazing_cells, 7);  // all but the two ends (each judged from one side only)
  EXPECT_LE(grazing.eq3_moving, 2);
  const MovingDetection leg = detect(75, false);
  EXPECT_EQ(leg.objects.size(), 1u);
  EXPECT_EQ(leg.grazing_cells, 0);
  const MovingDetection off = detect(0, true);
  EXPECT_EQ(off.objects.size(), 1u);
  EXPECT_EQ(off.grazing_cells, 0);
  MovingObjectOptions bad;
  bad.max_incidence_deg = 90;
  EXPECT_THROW(MovingObjectDetector{bad}, std::invalid_argument);
  bad.max_incidence_deg = 75;
  bad.incidence_window = 0;
  EXPECT_THROW(MovingObjectDetector{bad}, std::invalid_argument);
}

// A cluster under min_cells kept by the hysteresis gate is reported only when the scan has
// min_support_cells non-static hits there: a person seen by 2 returns is not reported.
TEST(MovingObjectDetectorTest, ObjectNeedsSupportOfMinSupportHits) {
  for (const int support : {0, 3}) {
    MovingObjectOptions m;
    m.min_support_cells = support;
    OccupancyGrid grid(Grid());
    MovingObjectDetector detector(m);
    LaserScan s = SeenThroughFan(grid);
    // An object approaching along the line of sight (3 cm a scan) seen by 5 beams, ...
    for (int k = 0; k < 5; ++k) {
      for (int i = 0; i < 9; ++i) s.ranges[i] = i >= 2 && i < 7 ? static_cast<float>(4.0 - 0.03 * k) : 8.0f;
      grid.InsertScan(s);
      ASSERT_EQ(detector.Detect(grid, Eigen::Vector2d::Zero()).objects.size(), 1u) << "scan " << k;
    }
    // ... then by 2: a cluster of 2 cells within the gate.
    for (int i = 0; i < 9; ++i) s.ranges[i] = i == 4 || i == 5 ? static_cast<float>(4.0 - 0.03 * 5) : 8.0f;
    grid.InsertScan(s);
    const auto det = detector.Detect(grid, Eigen::Vector2d::Zero());
    if (support == 0) {
      EXPECT_EQ(det.objects.size(), 1u);
      EXPECT_EQ(det.kept_by_gate, 1);
    } else {
      EXPECT_TRUE(det.objects.empty());
      EXPECT_EQ(det.unsupported, 1);
    }
  }
}

// A walker that leaves the field of view for a few scans and comes back where Eq. 3 cannot
// see it (free space never observed) is taken up again by the continuation from the lost
// object's prediction; forgotten at once (lost_max_scans = 0), it is not found again.
TEST(MovingObjectDetectorTest, LostObjectIsTakenUpAgain) {
  MovingObjectOptions with;
  with.continue_max_scans = 20;  // continued before and after the gap
  MovingObjectOptions without = with;
  without.lost_max_scans = 0;
  const auto a = ThroughAGap(with);
  const auto b = ThroughAGap(without);
  ASSERT_GE(a.size(), 5u);
  int found_with = 0, found_without = 0;
  for (bool f : a) found_with += f;
  for (bool f : b) found_without += f;
  EXPECT_GE(found_with, static_cast<int>(a.size()) - 1);
  EXPECT_EQ(found_without, 0);
}

TEST(MovingObjectDetectorTest, WalkerIsOneMovingObjectAtTheRightPlace) {
  OccupancyGrid grid(Grid());
  MovingObjectDetector detector({});
  std::mt19937 rng(3);
  int found = 0, scans = 0;
  for (int k = 0; k < 100; ++k) {
    Eigen::Vector2d body;
    grid.InsertScan(WalkerScan(k / 40.0, rng, &body));
    const auto det = detector.Detect(grid);
    if (k < 20) continue;  // let the grid see the free space first
    ++scans;
    if (det.objects.size() == 1 && (det.objects[0].centroid - body).norm() < 0.25) ++found;
    for (const auto& o : det.objects) EXPECT_LT(o.centroid.x(), 8.0) << "object on the wall, scan " << k;
  }
  EXPECT_GE(found, scans * 9 / 10);
}

// The hysteresis gate only continues objects: when no cluster can reach min_cells, nothing
// is ever reported, gate or not.
TEST(MovingObjectDetectorTest, GateNeverStartsAnObject) {
  OccupancyGrid grid(Grid());
  MovingObjectOptions m;
  m.min_cells = 1000;
  m.track_gate_m = 1.0;
  MovingObjectDetector detector(m);
  std::mt19937 rng(3);
  int dropped = 0;
  for (int k = 0; k < 60; ++k) {
    Eigen::Vector2d body;
    grid.InsertScan(WalkerScan(k / 40.0, rng, &body));
    const auto det = detector.Detect(grid);
    EXPECT_TRUE(det.objects.empty()) << "scan " << k;
    EXPECT_EQ(det.kept_by_gate, 0);
    dropped += det.dropped_small;
  }
  EXPECT_GT(dropped, 0);  // the walker's clusters were there, and dropped
}

// Track-before-detect continuation: a walker whose Eq. 3 cells vanish (it walks into space
// never seen free) stays one object at the right place; without continuation it is lost.
TEST(MovingObjectDetectorTest, ContinuationKeepsAWalkerWithoutEq3Cells) {
  MovingObjectOptions with;
  with.continue_max_scans = 10;
  MovingObjectOptions without = with;
  without.continue_gate_m = 0;
  without.lost_max_scans = 0;  // nor the memory of lost objects
  const auto a = IntoBlindSector(with);
  const auto b = IntoBlindSector(without);
  ASSERT_GE(a.size(), 8u);
  int found_with = 0, found_without = 0;
  for (bool f : a) found_with += f;
  for (bool f : b) found_without += f;
  EXPECT_GE(found_with, static_cast<int>(a.size()) - 1) << "continued scans";
  EXPECT_EQ(found_without, 0) << "Eq. 3 alone";
}

// The continuation ends after continue_max_scans scans without an Eq. 3 cluster: no ghost
// (with 10 the same walker is found in every one of these scans, test above).
TEST(MovingObjectDetectorTest, ContinuationStopsAfterMaxScans) {
  MovingObjectOptions m;
  m.continue_max_scans = 3;
  const auto f = IntoBlindSector(m);
  ASSERT_GE(f.size(), 8u);
  EXPECT_FALSE(f[f.size() - 1]);
  EXPECT_FALSE(f[f.size() - 2]);
}

// Continuation, like the gate, never starts an object: isolated hits still need min_cells.
TEST(MovingObjectDetectorTest, ContinuationNeverStartsAnObject) {
  OccupancyGrid grid(Grid());
  MovingObjectOptions m;
  m.min_cells = 1000;
  m.continue_gate_m = 1.0;
  m.continue_max_scans = 100;
  MovingObjectDetector detector(m);
  std::mt19937 rng(3);
  Eigen::Vector2d body(3.0, -1.5);
  for (int k = 0; k < 60; ++k) {
    body += Eigen::Vector2d(k < 30 ? 0.0 : 0.03, k < 30 ? 0.03 : 0.0);
    grid.InsertScan(LegsScan(body, rng));
    const auto det = detector.Detect(grid);
    EXPECT_TRUE(det.objects.empty()) << "scan " << k;
    EXPECT_EQ(det.continued, 0);
  }
}

// SPEC §3 read literally stays selectable, and the persistent rule's count must fit in J.
TEST(MovingObjectDetectorTest, StaticRulesAreSelectableAndChecked) {
  MovingObjectOptions m;
  m.static_rule = StaticNeighbourRule::kConfident;
  m.static_min_probability = 0.5;
  m.static_max_free = -1;
  m.track_gate_m = 0;
  EXPECT_NO_THROW(MovingObjectDetector{m});
  m.static_rule = StaticNeighbourRule::kPersistent;
  m.static_min_occupied = 12;
  auto o = Grid();
  o.history_scans = 8;
  OccupancyGrid grid(o);
  MovingObjectDetector d(m);
  try {
    d.Detect(grid);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("static_min_occupied"), std::string::npos);
  }
  m.track_min_cells = m.min_cells + 1;
  EXPECT_THROW(MovingObjectDetector{m}, std::invalid_argument);
  MovingObjectOptions c;
  c.continue_max_scans = 0;
  EXPECT_THROW(MovingObjectDetector{c}, std::invalid_argument);
  c = {};
  c.max_step_m = 0;
  EXPECT_THROW(MovingObjectDetector{c}, std::invalid_argument);
  c = {};
  c.max_depth_m = -0.1;
  EXPECT_THROW(MovingObjectDetector{c}, std::invalid_argument);
  c = {};
  c.lost_max_scans = -1;
  EXPECT_THROW(MovingObjectDetector{c}, std::invalid_argument);
  c = {};
  c.lost_gate_growth_m = -0.01;
  EXPECT_THROW(MovingObjectDetector{c}, std::invalid_argument);
  c = {};
  c.min_support_cells = -1;
  EXPECT_THROW(MovingObjectDetector{c}, std::invalid_argument);
}

TEST(MovingObjectDetectorTest, Eq3NeedsMoreFreeThanNTimesOccupied) {
  auto o = Grid();
  o.history_scans = 8;
  OccupancyGrid grid(o);
  LaserScan through;
  through.max_range = 30;
  through.ranges = {2.0f};
  LaserScan hit = through;
  hit.ranges = {1.005f};
  const CellIndex c = grid.WorldToCell({1.005, 0.0});
  for (int k = 0; k < 3; ++k) grid.InsertScan(through);  // sigma = 3
  grid.InsertScan(hit);                                  // mu = 1, OG > 0.5
  EXPECT_GT(grid.Probability(c), 0.5);
  EXPECT_TRUE(MovingObjectDetector::IsMoving(grid, c, 2));   // 3 > 2 * 1
  EXPECT_FALSE(MovingObjectDetector::IsMoving(grid, c, 3));  // 3 > 3 fails
}

TEST(MovingObjectDetectorTest, AllObservedCandidatesNeedTheGridOption) {
  OccupancyGrid grid(Grid());
  MovingObjectOptions m;
  m.candidates = CandidateCells::kAllObserved;
  MovingObjectDetector detector(m);
  EXPECT_THROW(detector.Detect(grid), std::invalid_argument);
}

TEST(MovingObjectDetectorTest, OptionsNameTheBadField) {
  MovingObjectOptions m;
  m.cluster_distance_m = -1;
  try {
    MovingObjectDetector d(m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cluster_distance_m"), std::string::npos);
  }
}

}  // namespace lookout::grid
