// The laser side of the runtime on the project's grid (SPEC §2-3): scans from a provider
// (the scenario simulator or a log) go into the occupancy grid, moving objects are
// extracted after each scan, and their centroids (with their person-likeness when a leg
// model is given) are the LaserFrame. Renders the grid view
// of the paper's Fig. 8 for the side-by-side output.
//
// Thread safety: one thread.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "datasets/laser_log_reader.h"
#include "datasets/simulator.h"
#include "detect/grid/grid_renderer.h"
#include "detect/grid/laser_pipeline.h"
#include "detect/pointing/sources.h"

namespace lookout::run {

// Produces the next scan (and the truth, when known); false at the end.
using ScanProvider =
    std::function<bool(LaserScan* scan, std::vector<pointing::TruthPerson>* truth, bool* has_truth)>;

// Scans of a simulator run, with its ground truth. The simulator must outlive the provider.
ScanProvider SimulatorScans(datasets::Simulator& simulator);
// Scans of a log already read; timestamps of 0 or going backwards are replaced by
// index / rate_hz (old logs carry garbage times).
ScanProvider LogScans(std::shared_ptr<const datasets::LaserLog> log, double rate_hz);

// Scans of a live sensor: `read` waits (bounded) for the next one and returns false when
// none came in time. The provider keeps asking until a scan comes, and ends the run after
// max_silence_s of host time without one, once duration_s (> 0) of laser time has passed
// since the first scan, or after max_scans (> 0) scans, whichever comes first. Laser time
// is the scans' own timestamps. After a failed
// read it pauses retry_pause_s: a driver waiting to reconnect fails at once, without the
// pause the loop would spin a core for the whole reconnect interval.
struct LiveScanOptions {
  double duration_s = 0;     // 0: no limit
  double max_silence_s = 5;
  double retry_pause_s = 0.002;
  // A count, not a time: how many scans a loop that may skip scans (newest_only) handles
  // does not depend on how fast the host is (tests; no configuration key).
  long max_scans = 0;        // 0: no limit
};
// `stop` (when given) is polled between failed reads: a run told to stop while the sensor
// is silent ends without waiting out max_silence_s.
ScanProvider LiveScans(std::function<bool(LaserScan*)> read, const LiveScanOptions& options,
                       std::function<bool()> stop = {});

struct GridLaserSourceOptions {
  grid::OccupancyGridOptions grid;
  grid::MovingObjectOptions objects;
  // Correct the scans' poses against the map before the grid (laser.scan_matching; the
  // corrected robot pose is the frame's, so the pointing geometry uses it too).
  bool scan_matching = true;
  grid::ScanMatcherOptions matcher;
  // Report only objects whose track moved consistently (laser.track_motion), fragments.
  grid::ObjectEvidenceOptions evidence;
  grid::ObjectTrackerOptions tracker;  // the motion check's tracker (moving_min_*)
  // Person-likeness (laser.leg_model, laser.legs): with a model, each frame carries its
  // objects' person_score (LaserFrame::person_scores) and, with legs.add_legs, the leg
  // rules' objects too (grid::PersonLegOptions). No model: person_scores stays empty.
  grid::PersonLegOptions legs;
  // The robot's own body in the laser frame (laser.self_boxes): its returns are dropped.
  grid::SelfFilterOptions self_filter;
  double view_width_m = 20;       // render window around the robot
  double view_metres_per_pixel = 0.04;
};

class GridLaserSource : public pointing::LaserSource {
 public:
  GridLaserSource(const GridLaserSourceOptions& options, ScanProvider provider);
  bool Next(pointing::LaserFrame* frame) override;
  cv::Mat RenderView(const Pose2D& robot, const std::optional<Eigen::Vector2d>& target) override;

  const grid::OccupancyGrid& grid() const { return pipeline_.grid(); }

 private:
  GridLaserSourceOptions options_;
  ScanProvider provider_;
  grid::LaserPipeline pipeline_;  // insert and detect; the runtime tracks
  LaserScan scan_;
};

}  // namespace lookout::run
