#include "tools/run/simulated_camera.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "datasets/list_file.h"
#include "detect/pointing/camera_geometry.h"

namespace lookout::run {

void SimulatedCameraOptions::Validate() const {
  auto bad = [](const char* field, double v, const char* why) {
    throw std::invalid_argument(std::string("simulated camera: ") + field + " = " +
                                std::to_string(v) + " " + why);
  };
  if (width < 16) bad("width", width, "must be >= 16");
  if (height < 16) bad("height", height, "must be >= 16");
  if (!(fov_rad > 0 && fov_rad < 3.0)) bad("fov_rad", fov_rad, "must be in (0, 3)");
  if (!(camera_height_m > 0)) bad("camera_height_m", camera_height_m, "must be > 0");
  if (!(person_height_m > camera_height_m))
    bad("person_height_m", person_height_m, "must exceed camera_height_m");
}

std::vector<cv::Mat> LoadPersonCrops(const std::filesystem::path& list, int* skipped) {
  const auto entries = datasets::ReadListFile(list, list.parent_path());
  std::vector<cv::Mat> crops;
  int bad = 0;
  for (const auto& e : entries) {
    cv::Mat img = cv::imread(e.path.string(), cv::IMREAD_COLOR);
    if (img.empty()) {
      ++bad;
      continue;
    }
    crops.push_back(img);
  }
  if (skipped) *skipped = bad;
  if (crops.empty())
    throw std::runtime_error("person crops: no image could be read from " + list.string());
  return crops;
}

SimulatedCamera::SimulatedCamera(const SimulatedCameraOptions& options,
                                 const datasets::Scenario& scenario, std::vector<cv::Mat> crops)
    : options_(options), scenario_(scenario), crops_(std::move(crops)) {
  options_.Validate();
  focal_ = (options_.width / 2.0) / std::tan(options_.fov_rad / 2);
  for (const auto& poly : scenario_.World()) {
    double h = options_.wall_height_m;
    cv::Vec3b c(150, 160, 170);
    if (poly.name == "aircraft") {
      h = options_.aircraft_height_m;
      c = cv::Vec3b(215, 215, 210);
    } else if (poly.name == "box") {
      h = options_.box_height_m;
      c = cv::Vec3b(60, 110, 170);
    }
    double along = 0;
    const size_t n = poly.vertices.size();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d a = poly.vertices[i], b = poly.vertices[(i + 1) % n];
      edges_.push_back({a, b, h, c, along});
      along += (b - a).norm();
    }
  }
  depth_.resize(options_.width);
}

namespace {

// Ray (origin o, unit direction d) against segment ab: distance, or +inf.
double RaySegment(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& a,
                  const Eigen::Vector2d& b, double* s_out) {
  const Eigen::Vector2d e = b - a;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::abs(den) < 1e-12) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d w = a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / den;
  const double s = (w.x() * d.y() - w.y() * d.x()) / den;
  if (t <= 1e-6 || s < 0 || s > 1) return std::numeric_limits<double>::infinity();
  *s_out = s;
  return t;
}

}  // namespace

bool SimulatedCamera::Grab(double t, const Pose2D& robot, double pan, pointing::CameraFrame* frame) {
  const int W = options_.width, H = options_.height;
  const double cx = W / 2.0, cy = H / 2.0;
  const Eigen::Vector2d cam = pointing::RobotToGlobal(robot, {options_.mount.x, options_.mount.y});
  const double heading = robot.theta + options_.mount.theta + pan;
  cv::Mat img(H, W, CV_8UC3);
  // Sky and ground, with a gradient so that the background is not flat.
  for (int v = 0; v < H; ++v) {
    cv::Vec3b c = v < cy ? cv::Vec3b(235 - v / 6, 210 - v / 8, 180)
                         : cv::Vec3b(95 + (v - H / 2) / 5, 100 + (v - H / 2) / 5, 105 + (v - H / 2) / 5);
    img.row(v).setTo(cv::Scalar(c[0], c[1], c[2]));
  }
  for (int u = 0; u < W; ++u) {
    const double a = std::atan((cx - (u + 0.5)) / focal_);  // pinhole ray of this column
    const Eigen::Vector2d d(std::cos(heading + a), std::sin(heading + a));
    double best = std::numeric_limits<double>::infinity(), best_s = 0;
    const Edge* hit = nullptr;
    for (const Edge& e : edges_) {
      double s = 0;
      const double r = RaySegment(cam, d, e.a, e.b, &s);
      if (r < best) {
        best = r;
        best_s = s;
        hit = &e;
      }
    }
    if (!hit) {
      depth_[u] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double z = best * std::cos(a);
    depth_[u] = z;
    const int top = std::clamp(static_cast<int>(cy - focal_ * (hit->height - options_.camera_height_m) / z), 0, H);
    const int bottom = std::clamp(static_cast<int>(cy + focal_ * options_.camera_height_m / z), 0, H);
    // Panels 1 m wide with a darker seam, shaded by distance.
    const double along = hit->length_before + best_s * (hit->b - hit->a).norm();
    const double frac = along - std::floor(along);
    const double shade = (frac < 0.06 ? 0.55 : 1.0) / (1.0 + 0.04 * best);
    const cv::Vec3b c(static_cast<uchar>(hit->colour[0] * shade),
                      static_cast<uchar>(hit->colour[1] * shade),
                      static_cast<uchar>(hit->colour[2] * shade));
    for (int v = top; v < bottom; ++v) img.at<cv::Vec3b>(v, u) = c;
  }

  frame->people.clear();
  frame->has_people_truth = !crops_.empty();
  if (!crops_.empty()) {
    struct Seen {
      int id;
      double z, u, h;
    };
    std::vector<Seen> seen;
    for (const auto& p : scenario_.PeopleAt(t)) {
      const Eigen::Vector2d rel = p.position - cam;
      const double x = std::cos(heading) * rel.x() + std::sin(heading) * rel.y();
      const double y = -std::sin(heading) * rel.x() + std::cos(heading) * rel.y();
      if (x < 0.5) continue;
      const double u = cx - focal_ * y / x;
      const double h = focal_ * options_.person_height_m / x;
      if (u + h < 0 || u - h > W) continue;
      seen.push_back({p.id, x, u, h});
    }
    std::sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) { return a.z > b.z; });
    const cv::Rect whole(0, 0, W, H);
    std::vector<cv::Rect> boxes;
    for (const Seen& s : seen) {
      const cv::Mat& crop = crops_[static_cast<size_t>(s.id * 7919) % crops_.size()];
      const double k = s.h / 96.0;  // H96: the person is 96 px tall in the crop
      const double v_feet = cy + focal_ * options_.camera_height_m / s.z;
      const double v_mid = v_feet - s.h / 2;
      const cv::Rect dst(static_cast<int>(std::lround(s.u - 48 * k)),
                         static_cast<int>(std::lround(v_mid - 80 * k)),
                         std::max(1, static_cast<int>(std::lround(96 * k))),
                         std::max(1, static_cast<int>(std::lround(160 * k))));
      const cv::Rect vis = dst & whole;
      if (vis.area() == 0) continue;
      cv::Mat scaled;
      cv::resize(crop, scaled, dst.size(), 0, 0, k < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
      // Feathered paste: full weight on the person, fading towards the crop border.
      for (int v = vis.y; v < vis.y + vis.height; ++v) {
        const double fy = (v - dst.y + 0.5) / dst.height;  // 0..1
        const double wy = std::clamp(std::min(fy, 1 - fy) / 0.08, 0.0, 1.0);
        for (int u = vis.x; u < vis.x + vis.width; ++u) {
          if (depth_[u] < s.z) continue;  // a nearer wall hides this column
          const double fx = (u - dst.x + 0.5) / dst.width;
          const double w = wy * std::clamp(std::min(fx, 1 - fx) / 0.15, 0.0, 1.0);
          cv::Vec3b& o = img.at<cv::Vec3b>(v, u);
          const cv::Vec3b& c = scaled.at<cv::Vec3b>(v - dst.y, u - dst.x);
          // + 0.5 and truncation: lround for these non-negative values, without the call.
          for (int ch = 0; ch < 3; ++ch)
            o[ch] = static_cast<uchar>(w * c[ch] + (1 - w) * o[ch] + 0.5);
        }
      }
      const cv::Rect body(static_cast<int>(std::lround(s.u - 0.205 * s.h)),
                          static_cast<int>(std::lround(v_feet - s.h)),
                          static_cast<int>(std::lround(0.41 * s.h)),
                          static_cast<int>(std::lround(s.h)));
      pointing::VisiblePerson vp;
      vp.id = s.id;
      vp.box = body & whole;
      // Unoccluded: (almost) all of the body in the image, no wall in front of its
      // columns, and no nearer person (drawn later) covering much of it.
      int blocked = 0;
      for (int u = std::max(0, body.x); u < std::min(W, body.x + body.width); ++u)
        blocked += depth_[u] < s.z;
      const bool inside = vp.box.area() >= 0.9 * body.area() && body.x >= 0 &&
                          body.x + body.width <= W;
      vp.unoccluded = inside && blocked <= body.width / 10;
      frame->people.push_back(vp);
      boxes.push_back(body);
    }
    // Nearer people (later in the list) covering a farther one occlude it.
    for (size_t i = 0; i < frame->people.size(); ++i)
      for (size_t j = i + 1; j < frame->people.size(); ++j)
        if ((boxes[i] & boxes[j]).area() > 0.2 * boxes[i].area())
          frame->people[i].unoccluded = false;
  }
  frame->image = img;
  return true;
}

}  // namespace lookout::run
