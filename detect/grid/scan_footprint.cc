#include "detect/grid/scan_footprint.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

namespace lookout::grid {
namespace {

// atan2 to within 1.2e-5 rad (a minimax polynomial after octant reduction; checked
// against std::atan2 in the test), four times cheaper than std::atan2f. Rays and queried
// cells use the same function, so comparing two angles errs by at most 2.4e-5.
inline float FastAtan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0.0f) return 0.0f;
  const float z = mn / mx, z2 = z * z;
  float r = ((((0.0208351f * z2 - 0.0851330f) * z2 + 0.1801410f) * z2 - 0.3302995f) * z2 + 0.9998660f) * z;
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0.0f) r = 3.14159274f - r;
  return y < 0.0f ? -r : r;
}

constexpr float kPi = std::numbers::pi_v<float>, kTwoPi = 2 * kPi;

}  // namespace

// The buckets span [-pi - 1e-3, pi + 1e-3] (kBucketWidth): bucket b starts at BucketStart(b),
// and an angle lies BucketPosition(angle) buckets from the first start.
float ScanFootprint::BucketStart(int b) { return -kPi - 1e-3f + b * kBucketWidth; }
float ScanFootprint::BucketPosition(float angle) { return (angle + kPi + 1e-3f) * (1.0f / kBucketWidth); }

float ScanFootprint::Angle(int dx, int dy) {
  return FastAtan2(static_cast<float>(dy), static_cast<float>(dx));
}

void ScanFootprint::Reset(CellIndex origin) {
  origin_ = origin;
  origin_seen_ = false;
  rays_.clear();
}

void ScanFootprint::AddRay(CellIndex end, int visited) {
  if (visited <= 0) return;
  origin_seen_ = true;  // every ray's first cell is the origin
  if (visited == 1 || end == origin_) return;
  rays_.push_back({Angle(end.x - origin_.x, end.y - origin_.y), end.x, end.y, visited});
}

void ScanFootprint::Finish() {
  // A scan's rays come nearly sorted (beam order is angle order), so this is cheap.
  std::sort(rays_.begin(), rays_.end(), [](const Ray& a, const Ray& b) { return a.angle < b.angle; });
  // bucket_[b]: the first ray whose angle is at least the start of bucket b;
  // longest_[b]: the most cells a ray in bucket b visited.
  size_t i = 0;
  for (int b = 0; b <= kBuckets; ++b) {
    const float start = BucketStart(b);
    int32_t longest = 0;
    while (i < rays_.size() && rays_[i].angle < start) longest = std::max(longest, rays_[i++].visited);
    bucket_[b] = static_cast<uint32_t>(i);
    if (b > 0) longest_[b - 1] = longest;
  }
  longest_[kBuckets] = 0;
  for (; i < rays_.size(); ++i) longest_[kBuckets] = std::max(longest_[kBuckets], rays_[i].visited);
}

int32_t ScanFootprint::Longest(float lo, float hi) const {
  // Buckets one wider on each side, as in FirstAtLeast.
  const int b0 = std::clamp(static_cast<int>(BucketPosition(lo)) - 1, 0, kBuckets);
  const int b1 = std::clamp(static_cast<int>(BucketPosition(hi)) + 1, 0, kBuckets);
  int32_t longest = 0;
  for (int b = b0; b <= b1; ++b) longest = std::max(longest, longest_[b]);
  return longest;
}

size_t ScanFootprint::FirstAtLeast(float angle) const {
  const float u = BucketPosition(angle);
  if (!(u > 0.0f)) return 0;
  if (u >= kBuckets) return rays_.size();
  // One bucket early: the bucket starts here and in Finish may round apart.
  size_t i = bucket_[std::max(0, static_cast<int>(u) - 1)];
  while (i < rays_.size() && rays_[i].angle < angle) ++i;
  return i;
}

bool ScanFootprint::OnRay(CellIndex s, CellIndex e, int visited, CellIndex c) {
  // TraceLine (bresenham.h) steps the major axis every step; after k steps the minor axis
  // has moved floor((2 B k + A) / (2 A)) cells (A, B: the major and minor extents), which
  // follows from its error term err = A - B - k B + m A and the test 2 err <= A (x-major;
  // the y-major test 2 err >= -B gives the same form). Checked exhaustively against
  // TraceLine in tests/detect/grid/scan_footprint_test.cc.
  // m == floor(v / (2 A)) is tested as 2 A m <= v < 2 A (m + 1), without a division;
  // 64-bit: exact for any grid of up to 1e6 cells a side (Validate).
  const int64_t a = std::abs(e.x - s.x), b = std::abs(e.y - s.y);
  const int gx = s.x < e.x ? 1 : -1, gy = s.y < e.y ? 1 : -1;
  const int64_t ox = static_cast<int64_t>(c.x - s.x) * gx, oy = static_cast<int64_t>(c.y - s.y) * gy;
  const auto minor_is = [](int64_t k, int64_t major, int64_t minor, int64_t m) {
    const int64_t v = 2 * minor * k + major;
    return 2 * major * m <= v && v < 2 * major * (m + 1);
  };
  if (a >= b) {
    if (ox < 0 || ox >= visited) return false;
    if (a == 0) return oy == 0;
    return minor_is(ox, a, b, oy);
  }
  if (oy < 0 || oy >= visited) return false;
  return minor_is(oy, b, a, ox);
}

bool ScanFootprint::ObservedFree(CellIndex c) const {
  if (c == origin_) return origin_seen_;
  // A cell of a ray lies within half a cell of the ray's line across its minor axis, so
  // within 0.5 / d radians of its direction at distance d (asin(x) <= 1.0472 x for
  // x <= 0.5); the margin covers the float angles and FastAtan2's error.
  // (0.5236 / the Chebyshev distance: no smaller than that bound, no square root.)
  const int cheb = std::max(std::abs(c.x - origin_.x), std::abs(c.y - origin_.y));
  const float theta = Angle(c.x - origin_.x, c.y - origin_.y);
  const float delta = 0.5236f / static_cast<float>(cheb) + 2e-4f;
  // A cell on a ray is its Chebyshev distance from the origin steps along it, so a ray
  // that visited no more cells than that cannot hold it: most cells at the ends of the
  // rays are rejected by the longest ray of their direction's buckets.
  const auto any_in = [&](float lo, float hi) {
    if (Longest(lo, hi) <= cheb) return false;
    for (size_t i = FirstAtLeast(lo); i < rays_.size() && rays_[i].angle <= hi; ++i) {
      const Ray& r = rays_[i];
      if (OnRay(origin_, {r.ex, r.ey}, r.visited, c)) return true;
    }
    return false;
  };
  if (any_in(theta - delta, theta + delta)) return true;
  if (theta - delta < -kPi && any_in(theta - delta + kTwoPi, kTwoPi)) return true;
  if (theta + delta > kPi && any_in(-kTwoPi, theta + delta - kTwoPi)) return true;
  return false;
}

}  // namespace lookout::grid
