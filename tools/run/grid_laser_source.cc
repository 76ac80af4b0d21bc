#include "tools/run/grid_laser_source.h"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <thread>

namespace lookout::run {

ScanProvider SimulatorScans(datasets::Simulator& simulator) {
  return [&simulator](LaserScan* scan, std::vector<pointing::TruthPerson>* truth, bool* has_truth) {
    datasets::SimulatedScan s;
    if (!simulator.Next(&s)) return false;
    *scan = std::move(s.scan);
    truth->clear();
    for (const auto& p : s.people) truth->push_back({p.id, p.odom});
    *has_truth = true;
    return true;
  };
}

ScanProvider LogScans(std::shared_ptr<const datasets::LaserLog> log, double rate_hz) {
  auto next = std::make_shared<size_t>(0);
  auto last_t = std::make_shared<double>(-1);
  return [log, next, last_t, rate_hz](LaserScan* scan, std::vector<pointing::TruthPerson>* truth,
                                      bool* has_truth) {
    if (*next >= log->scans.size()) return false;
    *scan = log->scans[*next];
    if (!(scan->timestamp > *last_t)) scan->timestamp = *last_t < 0 ? 0 : *last_t + 1.0 / rate_hz;
    *last_t = scan->timestamp;
    ++*next;
    truth->clear();
    *has_truth = false;
    return true;
  };
}

ScanProvider LiveScans(std::function<bool(LaserScan*)> read, const LiveScanOptions& options,
                       std::function<bool()> stop) {
  auto first_t = std::make_shared<double>(-1);
  auto scans = std::make_shared<long>(0);
  return [read = std::move(read), options, first_t, scans, stop = std::move(stop)](
             LaserScan* scan, std::vector<pointing::TruthPerson>* truth, bool* has_truth) {
    if (options.max_scans > 0 && *scans >= options.max_scans) return false;
    truth->clear();
    *has_truth = false;
    const auto silent_since = std::chrono::steady_clock::now();
    while (!read(scan)) {
      if (stop && stop()) return false;
      // A dead or unplugged sensor: the driver reconnects on its own; the run gives up
      // only after a long silence (each read is bounded by the driver's timeout).
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - silent_since).count() >=
          options.max_silence_s)
        return false;
      std::this_thread::sleep_for(std::chrono::duration<double>(options.retry_pause_s));
    }
    ++*scans;
    if (*first_t < 0) *first_t = scan->timestamp;
    return !(options.duration_s > 0 && scan->timestamp - *first_t > options.duration_s);
  };
}

namespace {

grid::LaserPipelineOptions PipelineOptions(const GridLaserSourceOptions& options) {
  grid::LaserPipelineOptions p;
  p.grid = options.grid;
  p.objects = options.objects;
  p.scan_matching = options.scan_matching;
  p.matcher = options.matcher;
  p.evidence = options.evidence;
  p.tracker = options.tracker;
  p.legs = options.legs;
  p.self_filter = options.self_filter;
  return p;
}

}  // namespace

GridLaserSource::GridLaserSource(const GridLaserSourceOptions& options, ScanProvider provider)
    : options_(options), provider_(std::move(provider)), pipeline_(PipelineOptions(options)) {}

bool GridLaserSource::Next(pointing::LaserFrame* frame) {
  std::vector<pointing::TruthPerson> truth;
  bool has_truth = false;
  if (!provider_(&scan_, &truth, &has_truth)) return false;
  const grid::MovingDetection& detection = pipeline_.Process(scan_);
  frame->t = scan_.timestamp;
  frame->robot = pipeline_.robot_pose();  // corrected by the scan matcher
  frame->objects.clear();
  frame->person_scores.clear();
  for (const auto& o : detection.objects) {
    frame->objects.push_back(o.centroid);
    if (options_.legs.model) frame->person_scores.push_back(o.person_score);
  }
  frame->has_truth = has_truth;
  frame->truth = std::move(truth);
  // The truth is in the scans' odometry frame; the objects are in the map frame.
  const Pose2D correction = pipeline_.correction();
  for (auto& p : frame->truth) p.position = correction.ToParent(p.position);
  return true;
}

cv::Mat GridLaserSource::RenderView(const Pose2D& robot,
                                    const std::optional<Eigen::Vector2d>& target) {
  grid::GridRenderOptions r;
  r.center = {robot.x, robot.y};
  r.width_m = r.height_m = options_.view_width_m;
  r.metres_per_pixel = options_.view_metres_per_pixel;
  r.outlines = grid::LaserBoxOutlines(options_.self_filter.boxes, pipeline_.laser_pose());
  if (options_.legs.model) r.person_min_score = options_.legs.model->decision_threshold;
  cv::Mat img = grid::RenderGrid(pipeline_.grid(), pipeline_.detection(), robot, r);
  if (target) {
    // The tracked target (magenta cross), on top of the grid renderer's nearest object.
    const double s = 1.0 / r.metres_per_pixel;
    const cv::Point p(static_cast<int>((target->x() - r.center.x()) * s + img.cols / 2.0),
                      static_cast<int>(img.rows / 2.0 - (target->y() - r.center.y()) * s));
    cv::drawMarker(img, p, cv::Scalar(255, 0, 255), cv::MARKER_CROSS, 18, 2);
  }
  return img;
}

}  // namespace lookout::run
