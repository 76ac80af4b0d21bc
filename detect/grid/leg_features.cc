#include "detect/grid/leg_features.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace lookout::grid {

const std::array<std::string_view, kLegFeatureCount> kLegFeatureNames = {
    "points",          "std_dev",         "median_dev",          "jump_prev",
    "jump_next",       "width",           "linearity",           "circularity",
    "radius",          "boundary_length", "boundary_regularity", "mean_curvature",
    "mean_angle_difference", "iav_mean",  "iav_std",             "range"};

void LegSegmentOptions::Validate() const {
  const auto bad = [](const char* field, double v, const char* want) {
    std::ostringstream s;
    s << "LegSegmentOptions." << field << " = " << v << ": " << want;
    throw std::invalid_argument(s.str());
  };
  if (!(jump_distance_m > 0) || !std::isfinite(jump_distance_m)) bad("jump_distance_m", jump_distance_m, "must be > 0");
  if (min_points < 1) bad("min_points", min_points, "must be >= 1");
  if (!(max_range_m >= 0) || !std::isfinite(max_range_m)) bad("max_range_m", max_range_m, "must be >= 0");
}

namespace {

double Angle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  // Unsigned angle between two vectors, robust near 0 and pi.
  return std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
}

double Median(std::vector<double> v) {
  const size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + n / 2, v.end());
  double m = v[n / 2];
  if (n % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + n / 2));
  return m;
}

}  // namespace

LegFeatures ComputeLegFeatures(const std::vector<Eigen::Vector2d>& p, double jump_prev, double jump_next) {
  if (p.empty()) throw std::invalid_argument("ComputeLegFeatures: no points");
  LegFeatures f{};
  const int n = static_cast<int>(p.size());
  Eigen::Vector2d c(0, 0);
  for (const auto& q : p) c += q;
  c /= n;
  f[kPoints] = static_cast<float>(n);
  double var = 0;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& q : p) {
    const Eigen::Vector2d d = q - c;
    var += d.squaredNorm();
    scatter += d * d.transpose();
  }
  f[kStdDev] = static_cast<float>(std::sqrt(var / n));
  std::vector<double> xs(n), ys(n);
  for (int i = 0; i < n; ++i) xs[i] = p[i].x(), ys[i] = p[i].y();
  const Eigen::Vector2d med(Median(xs), Median(ys));
  double md = 0;
  for (const auto& q : p) md += (q - med).norm();
  f[kMedianDev] = static_cast<float>(md / n);
  f[kJumpPrev] = static_cast<float>(std::min(jump_prev, kMaxJump));
  f[kJumpNext] = static_cast<float>(std::min(jump_next, kMaxJump));
  f[kWidth] = static_cast<float>((p.back() - p.front()).norm());
  // Total least squares line: the smallest eigenvalue of the scatter matrix is the sum of
  // squared perpendicular distances.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  const double linearity = std::max(0.0, eig.eigenvalues()(0));
  f[kLinearity] = static_cast<float>(linearity);
  // Algebraic circle fit on centred coordinates: u^2 + v^2 + a u + b v + c = 0.
  double radius = kMaxRadius, circularity = linearity;
  if (n >= 3) {
    Eigen::MatrixXd A(n, 3);
    Eigen::VectorXd rhs(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d d = p[i] - c;
      A(i, 0) = d.x(), A(i, 1) = d.y(), A(i, 2) = 1.0;
      rhs(i) = -d.squaredNorm();
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    qr.setThreshold(1e-9);
    if (qr.rank() == 3) {
      const Eigen::Vector3d s = qr.solve(rhs);
      const Eigen::Vector2d centre(-0.5 * s(0), -0.5 * s(1));
      const double r2 = centre.squaredNorm() - s(2);
      if (r2 > 0 && std::sqrt(r2) < kMaxRadius) {
        radius = std::sqrt(r2);
        circularity = 0;
        for (const auto& q : p) {
          const double e = radius - (q - c - centre).norm();
          circularity += e * e;
        }
      }
    }
  }
  f[kRadius] = static_cast<float>(radius);
  f[kCircularity] = static_cast<float>(circularity);
  double length = 0, length2 = 0;
  for (int i = 1; i < n; ++i) {
    const double d = (p[i] - p[i - 1]).norm();
    length += d;
    length2 += d * d;
  }
  f[kBoundaryLength] = static_cast<float>(length);
  if (n >= 2) {
    const double mean = length / (n - 1);
    f[kBoundaryRegularity] = static_cast<float>(std::sqrt(std::max(0.0, length2 / (n - 1) - mean * mean)));
  }
  if (n >= 3) {
    double curvature = 0, turn = 0, iav = 0, iav2 = 0;
    for (int i = 1; i + 1 < n; ++i) {
      const Eigen::Vector2d a = p[i] - p[i - 1], b = p[i + 1] - p[i], e = p[i + 1] - p[i - 1];
      const double area2 = std::abs(a.x() * b.y() - a.y() * b.x());  // twice the area
      const double den = a.norm() * b.norm() * e.norm();
      curvature += den > 0 ? 2.0 * area2 / den : 0.0;
      turn += Angle(a, b);
      const double ia = Angle(p.front() - p[i], p.back() - p[i]);
      iav += ia;
      iav2 += ia * ia;
    }
    const double m = n - 2;
    f[kMeanCurvature] = static_cast<float>(curvature / m);
    f[kMeanAngleDifference] = static_cast<float>(turn / m);
    f[kIavMean] = static_cast<float>(iav / m);
    f[kIavStd] = static_cast<float>(std::sqrt(std::max(0.0, iav2 / m - (iav / m) * (iav / m))));
  }
  f[kRange] = static_cast<float>(c.norm());
  return f;
}

std::vector<LaserSegment> SegmentScan(const LaserScan& scan, const LegSegmentOptions& options) {
  // Every run of returns closer than the jump distance, of any size (the jumps need the
  // neighbours), then the features of those large enough.
  struct Run {
    int first, last;
    std::vector<Eigen::Vector2d> points;
  };
  std::vector<Run> runs;
  const double jump2 = options.jump_distance_m * options.jump_distance_m;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    if (scan.Kind(i) != BeamKind::kHit) continue;
    const Eigen::Vector2d q = scan.Point(i);
    if (runs.empty() || (q - runs.back().points.back()).squaredNorm() > jump2)
      runs.push_back({static_cast<int>(i), static_cast<int>(i), {}});
    runs.back().points.push_back(q);
    runs.back().last = static_cast<int>(i);
  }
  std::vector<LaserSegment> out;
  for (size_t k = 0; k < runs.size(); ++k) {
    const Run& run = runs[k];
    if (static_cast<int>(run.points.size()) < options.min_points) continue;
    LaserSegment s;
    s.first_beam = run.first;
    s.last_beam = run.last;
    s.points = run.points;
    for (const auto& q : s.points) s.centroid_laser += q;
    s.centroid_laser /= static_cast<double>(s.points.size());
    if (options.max_range_m > 0 && s.centroid_laser.norm() > options.max_range_m) continue;
    const double jp = k > 0 ? (run.points.front() - runs[k - 1].points.back()).norm() : kMaxJump;
    const double jn = k + 1 < runs.size() ? (run.points.back() - runs[k + 1].points.front()).norm() : kMaxJump;
    s.features = ComputeLegFeatures(s.points, jp, jn);
    s.centroid = scan.laser_pose.ToParent(s.centroid_laser);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace lookout::grid
