#include "detect/grid/self_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/shortest_number.h"

namespace lookout::grid {
namespace {

[[noreturn]] void Bad(const std::string& field, double value, const std::string& why) {
  std::ostringstream m;
  m << field << " = " << value << ": " << why;
  throw std::invalid_argument(m.str());
}

void Positive(const std::string& field, double v) {
  if (!(v > 0) || !std::isfinite(v)) Bad(field, v, "must be > 0 and finite");
}

// x_min, y_min, x_max, y_max as shortest round-trip numbers, `separator` between them.
std::string JoinedCorners(const LaserBox& b, const char* separator) {
  std::string out = ShortestText(b.x_min);
  for (double v : {b.y_min, b.x_max, b.y_max}) out.append(separator).append(ShortestText(v));
  return out;
}

}  // namespace

void SelfFilterOptions::Validate() const {
  for (size_t i = 0; i < boxes.size(); ++i) {
    const LaserBox& b = boxes[i];
    const std::string at = "SelfFilterOptions.boxes[" + std::to_string(i) + "].";
    for (const auto& [name, v] : {std::pair{"x_min", b.x_min}, {"y_min", b.y_min}, {"x_max", b.x_max}, {"y_max", b.y_max}})
      if (!std::isfinite(v)) Bad(at + name, v, "must be finite");
    const auto above = [](const char* name, double v) {
      std::ostringstream m;
      m << "must be > " << name << " (" << v << ")";
      return m.str();
    };
    if (!(b.x_min < b.x_max)) Bad(at + "x_max", b.x_max, above("x_min", b.x_min));
    if (!(b.y_min < b.y_max)) Bad(at + "y_max", b.y_max, above("y_min", b.y_min));
  }
}

int ApplySelfFilter(const SelfFilterOptions& options, LaserScan* scan) {
  if (options.boxes.empty()) return 0;
  int marked = 0;
  for (size_t i = 0; i < scan->ranges.size(); ++i) {
    if (scan->Kind(i) != BeamKind::kHit) continue;
    const Eigen::Vector2d p = scan->Point(i);
    const double x = p.x(), y = p.y();
    for (const LaserBox& b : options.boxes) {
      if (!b.Contains(x, y)) continue;
      scan->ranges[i] = std::numeric_limits<float>::quiet_NaN();
      ++marked;
      break;
    }
  }
  return marked;
}

LaserBox ParseLaserBox(const std::string& text, const std::string& what) {
  double v[4];
  char tail = 0;
  std::string t = text;
  std::replace(t.begin(), t.end(), ',', ' ');
  std::istringstream in(t);
  for (double& x : v)
    if (!(in >> x)) throw std::invalid_argument(what + ": '" + text + "' is not x0,y0,x1,y1 (four numbers) [m]");
  if (in >> tail) throw std::invalid_argument(what + ": '" + text + "' has more than four numbers (x0,y0,x1,y1) [m]");
  SelfFilterOptions o;
  o.boxes = {{v[0], v[1], v[2], v[3]}};
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": '" + text + "': " + e.what());
  }
  return o.boxes[0];
}

std::string LaserBoxText(const LaserBox& b) { return JoinedCorners(b, ","); }

std::string LaserBoxesFlow(const std::vector<LaserBox>& boxes) {
  std::string out = "[";
  for (size_t i = 0; i < boxes.size(); ++i) out.append(i ? ", [" : "[").append(JoinedCorners(boxes[i], ", ")).append("]");
  return out + "]";
}

void SelfMaskEstimateOptions::Validate() const {
  const std::string at = "SelfMaskEstimateOptions.";
  Positive(at + "cell_m", cell_m);
  Positive(at + "max_range_m", max_range_m);
  if (!(min_fraction > 0 && min_fraction <= 1)) Bad(at + "min_fraction", min_fraction, "must be in (0, 1]");
  if (!(min_step_m >= 0) || !std::isfinite(min_step_m)) Bad(at + "min_step_m", min_step_m, "must be >= 0");
  if (!(min_turn_rad >= 0) || !std::isfinite(min_turn_rad)) Bad(at + "min_turn_rad", min_turn_rad, "must be >= 0");
  if (!(margin_m >= 0) || !std::isfinite(margin_m)) Bad(at + "margin_m", margin_m, "must be >= 0");
}

SelfMaskEstimator::SelfMaskEstimator(const SelfMaskEstimateOptions& options) : options_(options) {
  options_.Validate();
}

void SelfMaskEstimator::Add(const LaserScan& scan, const Pose2D& laser_pose) {
  // Against the last counted scan, not the previous one: a 40 Hz laser on a walking-pace
  // robot steps about a centimetre a scan, and a slow drift must add up too.
  const Pose2D& p = laser_pose;
  const bool moved = has_previous_ && (std::hypot(p.x - previous_.x, p.y - previous_.y) >= options_.min_step_m ||
                                       std::abs(Pose2D::NormalizeAngle(p.theta - previous_.theta)) >= options_.min_turn_rad);
  if (!has_previous_ || moved) previous_ = p, has_previous_ = true;
  if (!moved) return;
  ++moving_scans_;
  // A cell counts once a scan, however many of the scan's beams hit it.
  std::set<std::pair<int, int>> seen;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    if (scan.Kind(i) != BeamKind::kHit || scan.ranges[i] > options_.max_range_m) continue;
    const Eigen::Vector2d p = scan.Point(i);
    seen.insert({static_cast<int>(std::floor(p.x() / options_.cell_m)),
                 static_cast<int>(std::floor(p.y() / options_.cell_m))});
  }
  for (const auto& c : seen) ++hits_[c];
}

std::vector<LaserBox> SelfMaskEstimator::Boxes() const {
  std::set<std::pair<int, int>> body;
  for (const auto& [c, n] : hits_)
    if (n >= options_.min_fraction * moving_scans_) body.insert(c);
  // Connected groups (8-neighbourhood), each boxed with the margin.
  std::vector<LaserBox> boxes;
  while (!body.empty()) {
    std::vector<std::pair<int, int>> stack{*body.begin()};
    body.erase(body.begin());
    int x0 = stack[0].first, x1 = x0, y0 = stack[0].second, y1 = y0;
    while (!stack.empty()) {
      const auto [cx, cy] = stack.back();
      stack.pop_back();
      x0 = std::min(x0, cx), x1 = std::max(x1, cx), y0 = std::min(y0, cy), y1 = std::max(y1, cy);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          if (auto it = body.find({cx + dx, cy + dy}); it != body.end()) {
            stack.push_back(*it);
            body.erase(it);
          }
    }
    // Rounded outwards to whole centimetres: what a user types and reads.
    const double c = options_.cell_m, m = options_.margin_m;
    const auto cm = [](double v) { return std::round(v * 1e6) / 1e4; };  // rounding error off first
    const auto down = [&](double v) { return std::floor(cm(v)) / 100; };
    const auto up = [&](double v) { return std::ceil(cm(v)) / 100; };
    boxes.push_back({down(x0 * c - m), down(y0 * c - m), up((x1 + 1) * c + m), up((y1 + 1) * c + m)});
  }
  return boxes;
}

}  // namespace lookout::grid
