// `lookout bench grid`: the laser pipeline's speed on the paper's map (SPEC §6: 60 m x
// 80 m at 1 cm) with a simulated moving-robot UTM-30LX log, against the ceiling of a bare
// Bresenham log-odds loop over the same scans, in the same run.
#include <sys/resource.h>

#include <chrono>
#include <iomanip>
#include <iostream>

#include "datasets/simulator.h"
#include "detect/grid/bare_log_odds_grid.h"
#include "detect/grid/moving_object_detector.h"
#include "detect/grid/occupancy_grid.h"
#include "tools/command.h"

namespace {

double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: kilobytes
}

}  // namespace

LOOKOUT_COMMAND(BenchGrid, "bench grid", "laser grid pipeline vs a bare Bresenham log-odds loop") {
  namespace po = lookout::tools::po;
  namespace ds = lookout::datasets;
  namespace lg = lookout::grid;
  ds::SimulatorOptions sim;
  sim.scenario = ds::ScenarioKind::kMoving;
  std::string scenario = "moving";
  lg::OccupancyGridOptions g;
  lg::MovingObjectOptions m;
  po::options_description opts("options");
  opts.add_options()
      ("scenario", po::value(&scenario)->default_value(scenario), "simulated scenario: static | moving | crowded")
      ("seed", po::value(&sim.seed)->default_value(1), "simulation seed")
      ("duration", po::value(&sim.duration_s)->default_value(0.0), "seconds of log; 0 = the scenario's own (moving: 40 s, 1600 scans)")
      ("resolution", po::value(&g.resolution_m)->default_value(g.resolution_m), "cell side, m")
      ("history", po::value(&g.history_scans)->default_value(g.history_scans), "J");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "bench grid [options]", opts, vm)) return 0;
  try {
    sim.scenario = ds::ParseScenarioKind(scenario);
    sim.Validate();
    g.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  std::vector<lg::LaserScan> scans;
  for (auto& s : ds::Simulate(sim)) scans.push_back(std::move(s.scan));
  const double rss_before = PeakRssMiB();

  lg::OccupancyGrid grid(g);
  lg::MovingObjectDetector detector(m);
  int64_t cells = 0, objects = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& s : scans) {
    cells += grid.InsertScan(s).cells_visited;
    objects += static_cast<int64_t>(detector.Detect(grid).objects.size());
  }
  const double ours_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rss_ours = PeakRssMiB();

  lg::BareLogOddsGrid bare(g);
  int64_t bare_cells = 0;
  const auto t1 = std::chrono::steady_clock::now();
  for (const auto& s : scans) bare_cells += bare.InsertScan(s);
  const double bare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();

  const double n = static_cast<double>(scans.size());
  const double ours = n / ours_s, ceiling = n / bare_s;
  std::cout << std::fixed << std::setprecision(1)
            << "log: simulated '" << scenario << "' scenario, " << scans.size() << " scans x "
            << (scans.empty() ? 0 : scans[0].ranges.size()) << " beams; grid " << g.width_m << " x "
            << g.height_m << " m at " << g.resolution_m * 100 << " cm, J = " << g.history_scans << ", one thread\n"
            << "pipeline (grid, counters, Eq. 3, filter, clusters): " << ours << " scans/s  ("
            << std::setprecision(2) << cells / n / 1e6 << " M cells/scan, " << ours_s * 1e9 / cells
            << " ns/cell, " << objects / n << " objects/scan)\n"
            << std::setprecision(1) << "ceiling (bare Bresenham log-odds, dense int16): " << ceiling
            << " scans/s  (" << std::setprecision(2) << bare_cells / n / 1e6 << " M cells/scan, "
            << bare_s * 1e9 / bare_cells << " ns/cell)\n"
            << "ratio pipeline / ceiling: " << ours / ceiling << "\n"
            << "allocated cells: " << grid.AllocatedCells() << " (" << grid.AllocatedTiles()
            << " tiles), bytes per allocated cell: " << static_cast<double>(grid.BytesAllocated()) / grid.AllocatedCells()
            << ", grid heap " << std::setprecision(1) << grid.BytesAllocated() / 1048576.0 << " MiB\n"
            << "peak RSS: " << rss_before << " MiB after simulating, " << rss_ours
            << " MiB after the pipeline (before the ceiling's dense "
            << bare.Bytes() / 1048576.0 << " MiB array)\n";
  return 0;
}
