#include "detect/grid/scan_matcher.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/invalid_option.h"

namespace lookout::grid {
namespace {

[[noreturn]] void Bad(const char* field, double value, const char* want) {
  ThrowInvalidOption("ScanMatcherOptions", field, value, want);
}

bool Positive(double v) { return v > 0 && std::isfinite(v); }
bool NonNegative(double v) { return v >= 0 && std::isfinite(v); }

constexpr double kDeg = std::numbers::pi / 180;

}  // namespace

void ScanMatcherOptions::Validate() const {
  if (!(resolution_m >= 0.005 && resolution_m <= 0.5)) Bad("resolution_m", resolution_m, "must lie in [0.005, 0.5] m");
  if (!Positive(sigma_m) || sigma_m > 1.0) Bad("sigma_m", sigma_m, "must lie in (0, 1] m");
  if (!NonNegative(linear_window_m) || linear_window_m > 2.0)
    Bad("linear_window_m", linear_window_m, "must lie in [0, 2] m");
  if (!NonNegative(angular_window_deg) || angular_window_deg > 30)
    Bad("angular_window_deg", angular_window_deg, "must lie in [0, 30] deg");
  if (!Positive(angular_step_deg)) Bad("angular_step_deg", angular_step_deg, "must be > 0");
  if (refine_iterations < 0 || refine_iterations > 100)
    Bad("refine_iterations", refine_iterations, "must lie in [0, 100]");
  if (!NonNegative(min_range_m)) Bad("min_range_m", min_range_m, "must be >= 0");
  if (!(max_range_m > min_range_m) || !std::isfinite(max_range_m))
    Bad("max_range_m", max_range_m, "must be finite and > min_range_m");
  if (!NonNegative(point_spacing_m)) Bad("point_spacing_m", point_spacing_m, "must be >= 0");
  if (min_points < 3) Bad("min_points", min_points, "must be >= 3");
  if (!(min_score >= 0 && min_score <= 1)) Bad("min_score", min_score, "must lie in [0, 1]");
  if (!NonNegative(min_translation_m)) Bad("min_translation_m", min_translation_m, "must be >= 0");
  if (!NonNegative(min_rotation_deg)) Bad("min_rotation_deg", min_rotation_deg, "must be >= 0");
  if (!NonNegative(translation_cost)) Bad("translation_cost", translation_cost, "must be >= 0");
  if (!NonNegative(rotation_cost)) Bad("rotation_cost", rotation_cost, "must be >= 0");
}

ScanMatcher::ScanMatcher(const ScanMatcherOptions& options, const OccupancyGridOptions& extent)
    : options_(options) {
  options_.Validate();
  origin_x_ = extent.origin_x_m;
  origin_y_ = extent.origin_y_m;
  width_ = std::max(1, static_cast<int>(std::ceil(extent.width_m / options_.resolution_m)));
  height_ = std::max(1, static_cast<int>(std::ceil(extent.height_m / options_.resolution_m)));
  field_.assign(static_cast<size_t>(width_) * height_, 0);
  kernel_radius_ = static_cast<int>(std::ceil(3 * options_.sigma_m / options_.resolution_m));
}

int ScanMatcher::FieldAt(const Eigen::Vector2d& p) const {
  const int x = static_cast<int>(std::floor((p.x() - origin_x_) / options_.resolution_m));
  const int y = static_cast<int>(std::floor((p.y() - origin_y_) / options_.resolution_m));
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return 0;
  return field_[static_cast<size_t>(y) * width_ + x];
}

void ScanMatcher::CollectPoints(const LaserScan& scan) {
  points_.clear();
  const double s2 = options_.point_spacing_m * options_.point_spacing_m;
  Eigen::Vector2d last(1e300, 1e300);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    if (scan.Kind(i) != BeamKind::kHit) continue;
    const double r = scan.ranges[i];
    if (r < options_.min_range_m || r > options_.max_range_m) continue;
    const Eigen::Vector2d p = scan.Point(i);
    if ((p - last).squaredNorm() < s2) continue;
    points_.push_back(p);
    last = p;
  }
}

void ScanMatcher::Insert(const Pose2D& laser) {
  const double res = options_.resolution_m;
  const double inv2s2 = 1.0 / (2 * options_.sigma_m * options_.sigma_m);
  const int k = kernel_radius_;
  const double c = std::cos(laser.theta), s = std::sin(laser.theta);
  for (const Eigen::Vector2d& p : points_) {
    const double gx = c * p.x() - s * p.y() + laser.x, gy = s * p.x() + c * p.y() + laser.y;
    const double u = (gx - origin_x_) / res, v = (gy - origin_y_) / res;
    const int cx = static_cast<int>(std::floor(u)), cy = static_cast<int>(std::floor(v));
    if (cx < 0 || cy < 0 || cx >= width_ || cy >= height_) continue;
    // A hit within ~1 cm of one inserted before changes nothing worth the kernel.
    if (field_[static_cast<size_t>(cy) * width_ + cx] >= 250) continue;
    for (int dy = -k; dy <= k; ++dy) {
      const int y = cy + dy;
      if (y < 0 || y >= height_) continue;
      const double ey = (y + 0.5 - v) * res;
      for (int dx = -k; dx <= k; ++dx) {
        const int x = cx + dx;
        if (x < 0 || x >= width_) continue;
        const double ex = (x + 0.5 - u) * res;
        const int val = static_cast<int>(255.0 * std::exp(-(ex * ex + ey * ey) * inv2s2) + 0.5);
        uint8_t& f = field_[static_cast<size_t>(y) * width_ + x];
        if (val > f) f = static_cast<uint8_t>(val);
      }
    }
  }
}

double ScanMatcher::Evaluate(const Pose2D& pose, Eigen::Vector3d* gradient, Eigen::Matrix3d* hessian) const {
  // Bilinear interpolation between cell centres; G = dM/d(x, y, theta) per point:
  // Gauss-Newton on sum (1 - M)^2 needs sum G^T G and sum G^T (1 - M).
  const double res = options_.resolution_m, inv = 1.0 / res;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  double sum = 0;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector2d& p : points_) {
    const double rx = c * p.x() - s * p.y(), ry = s * p.x() + c * p.y();
    const double u = (rx + pose.x - origin_x_) * inv - 0.5, v = (ry + pose.y - origin_y_) * inv - 0.5;
    const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= width_ || y0 + 1 >= height_) continue;
    const double fx = u - x0, fy = v - y0;
    const uint8_t* row = &field_[static_cast<size_t>(y0) * width_ + x0];
    const double v00 = row[0], v10 = row[1], v01 = row[width_], v11 = row[width_ + 1];
    const double m = ((v00 * (1 - fx) + v10 * fx) * (1 - fy) + (v01 * (1 - fx) + v11 * fx) * fy) / 255.0;
    sum += m;
    if (gradient == nullptr) continue;
    const double dmx = ((v10 - v00) * (1 - fy) + (v11 - v01) * fy) / 255.0 * inv;
    const double dmy = ((v01 - v00) * (1 - fx) + (v11 - v10) * fx) / 255.0 * inv;
    // d(point)/d(theta) = (-ry, rx).
    const Eigen::Vector3d gi(dmx, dmy, -ry * dmx + rx * dmy);
    g += gi * (1.0 - m);
    h += gi * gi.transpose();
  }
  if (gradient) *gradient = g;
  if (hessian) *hessian = h;
  return points_.empty() ? 0.0 : sum / static_cast<double>(points_.size());
}

Pose2D ScanMatcher::Search(const Pose2D& seed) const {
  const double res = options_.resolution_m;
  const int nl = static_cast<int>(std::floor(options_.linear_window_m / res + 1e-9));
  const int na = static_cast<int>(std::floor(options_.angular_window_deg / options_.angular_step_deg + 1e-9));
  const int side = 2 * nl + 1;
  std::vector<int> scores(static_cast<size_t>(side) * side);
  const double n = static_cast<double>(points_.size());
  double best = -1;
  Pose2D best_pose = seed;
  for (int a = -na; a <= na; ++a) {
    const double dtheta = a * options_.angular_step_deg * kDeg;
    const double theta = seed.theta + dtheta;
    const double c = std::cos(theta), s = std::sin(theta);
    std::fill(scores.begin(), scores.end(), 0);
    for (const Eigen::Vector2d& p : points_) {
      const double gx = c * p.x() - s * p.y() + seed.x, gy = s * p.x() + c * p.y() + seed.y;
      const int cx = static_cast<int>(std::floor((gx - origin_x_) / res));
      const int cy = static_cast<int>(std::floor((gy - origin_y_) / res));
      if (cx - nl < 0 || cy - nl < 0 || cx + nl >= width_ || cy + nl >= height_) continue;
      const uint8_t* base = &field_[static_cast<size_t>(cy - nl) * width_ + (cx - nl)];
      int* out = scores.data();
      for (int dy = 0; dy < side; ++dy, base += width_, out += side)
        for (int dx = 0; dx < side; ++dx) out[dx] += base[dx];
    }
    for (int dy = 0; dy < side; ++dy)
      for (int dx = 0; dx < side; ++dx) {
        const double tx = (dx - nl) * res, ty = (dy - nl) * res;
        const double prior = std::exp(-(options_.translation_cost * (tx * tx + ty * ty) +
                                        options_.rotation_cost * dtheta * dtheta));
        const double score = scores[static_cast<size_t>(dy) * side + dx] / (255.0 * n) * prior;
        if (score > best) {
          best = score;
          best_pose = {seed.x + tx, seed.y + ty, theta};
        }
      }
  }
  return best_pose;
}

Pose2D ScanMatcher::Refine(const Pose2D& start) const {
  Pose2D pose = start;
  Eigen::Vector3d g;
  Eigen::Matrix3d h;
  double score = Evaluate(pose, &g, &h);
  const double max_step = options_.resolution_m;
  for (int it = 0; it < options_.refine_iterations; ++it) {
    // Levenberg-style damping keeps a flat direction (a corridor's axis) from running off.
    Eigen::Matrix3d a = h;
    a.diagonal().array() += 1e-3 * std::max(1.0, h.trace() / 3);
    Eigen::Vector3d step = a.ldlt().solve(g);
    if (!step.allFinite()) break;
    const double t = std::hypot(step.x(), step.y());
    if (t > max_step) step *= max_step / t;
    if (std::abs(step.z()) > 2 * kDeg) step *= 2 * kDeg / std::abs(step.z());
    bool improved = false;
    for (int half = 0; half < 4 && !improved; ++half, step *= 0.5) {
      const Pose2D next{pose.x + step.x(), pose.y + step.y(), Pose2D::NormalizeAngle(pose.theta + step.z())};
      Eigen::Vector3d g2;
      Eigen::Matrix3d h2;
      const double s2 = Evaluate(next, &g2, &h2);
      if (s2 > score) {
        pose = next, score = s2, g = g2, h = h2;
        improved = true;
      }
    }
    if (!improved || step.head<2>().norm() < 1e-5) break;
  }
  return pose;
}

ScanMatchResult ScanMatcher::Correct(const LaserScan& scan) {
  ScanMatchResult r;
  const Pose2D& odom = scan.laser_pose;
  r.laser_pose = correction_.Compose(odom);
  r.robot_pose = correction_.Compose(scan.robot_pose);
  if (!started_) {
    CollectPoints(scan);
    Insert(r.laser_pose);
    started_ = true;
    last_matched_odom_ = odom;
    last_match_scan_ = scans_;
    return r;
  }
  const Pose2D delta = last_matched_odom_.Inverse().Compose(odom);
  if (std::hypot(delta.x, delta.y) < options_.min_translation_m &&
      std::abs(delta.theta) < options_.min_rotation_deg * kDeg)
    return r;
  r.moved = true;
  // Only the scans the motion filter lets through are predicted and counted: a robot whose
  // odometry stands still is not driven on by the last unexplained motion.
  ++scans_;
  const Pose2D unpredicted = r.laser_pose;
  if (has_unexplained_) {
    const double f = static_cast<double>(scans_ - last_match_scan_) / static_cast<double>(match_gap_);
    r.laser_pose = r.laser_pose.Compose({unexplained_.x * f, unexplained_.y * f, unexplained_.theta * f});
    r.robot_pose = r.laser_pose.Compose(odom.Inverse().Compose(scan.robot_pose));
  }
  CollectPoints(scan);
  r.points = static_cast<int>(points_.size());
  if (r.points < options_.min_points) return r;
  const Pose2D found = Refine(Search(r.laser_pose));
  const double score = Evaluate(found, nullptr, nullptr);
  r.score = score;
  if (score < options_.min_score) {
    // New ground (the map does not hold enough of the scan yet): the prediction goes into
    // the map, so the next scans find their walls; the correction is kept.
    last_matched_odom_ = odom;
    Insert(r.laser_pose);
    return r;
  }
  correction_ = found.Compose(odom.Inverse());
  correction_.theta = Pose2D::NormalizeAngle(correction_.theta);
  last_matched_odom_ = odom;
  if (options_.predict_unexplained_motion) {
    unexplained_ = unpredicted.Inverse().Compose(found);
    match_gap_ = std::max(1L, scans_ - last_match_scan_);
    has_unexplained_ = true;
  }
  last_match_scan_ = scans_;
  Insert(found);
  r.matched = true;
  r.laser_pose = found;
  r.robot_pose = correction_.Compose(scan.robot_pose);
  return r;
}

}  // namespace lookout::grid
