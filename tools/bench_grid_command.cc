// `lookout bench grid`: the laser pipeline's speed on the paper's map (SPEC §6: 60 m x
// 80 m at 1 cm) with a simulated moving-robot UTM-30LX log, against the ceiling of a bare
// Bresenham log-odds loop over the same scans, in the same run. With --leg-model, the
// pipeline also runs with the person-likeness stage on (segments, features, classifier,
// leg rules: grid::PersonLegOptions), interleaved with the runs without it.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "datasets/simulator.h"
#include "tools/bench/bare_log_odds_grid.h"
#include "detect/grid/laser_pipeline.h"
#include "detect/grid/moving_object_detector.h"
#include "detect/grid/occupancy_grid.h"
#include "tools/command.h"

namespace {

double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: kilobytes
}

// Anonymous memory of this process backed by transparent huge pages, MiB (-1: unknown).
double AnonHugePagesMiB() {
  std::ifstream in("/proc/self/smaps_rollup");
  std::string key;
  double kb = 0;
  while (in >> key) {
    if (key == "AnonHugePages:") {
      in >> kb;
      return kb / 1024.0;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return -1.0;
}

}  // namespace

LOOKOUT_COMMAND(BenchGrid, "bench grid", "laser grid pipeline vs a bare Bresenham log-odds loop") {
  namespace po = lookout::tools::po;
  namespace ds = lookout::datasets;
  namespace lg = lookout::grid;
  ds::SimulatorOptions sim;
  // The loop scenario: a moving robot whose turns sweep its rays over the whole hangar
  // (the moving scenario drives straight along one line).
  sim.scenario = ds::ScenarioKind::kLoop;
  std::string scenario = "loop";
  lg::OccupancyGridOptions g;
  lg::MovingObjectOptions m;
  int repeat = 3;
  bool scan_matching = lg::LaserPipelineOptions{}.scan_matching;
  std::string leg_model_path;
  lg::PersonLegOptions legs;
  po::options_description opts("options");
  opts.add_options()
      ("scenario", lookout::tools::Defaulted(&scenario), "simulated scenario: static | moving | crowded | loop")
      ("seed", lookout::tools::Defaulted(&sim.seed), "simulation seed")
      ("duration", lookout::tools::Defaulted(&sim.duration_s), "length of the log [s] (0: the scenario's own; loop: 40 s, 1600 scans)")
      ("resolution", lookout::tools::Defaulted(&g.resolution_m), "cell side [m]")
      ("history", lookout::tools::Defaulted(&g.history_scans), "J: scans the counters remember [scans]")
      ("repeat", lookout::tools::Defaulted(&repeat), "runs of each measurement, interleaved; the best counts")
      ("leg-model", po::value(&leg_model_path), "FILE: leg classifier (.lkleg, e.g. models/legs_v1.lkleg): also time the pipeline with person-likeness and the leg rules on");
  lookout::tools::AddSwitch(opts, "legs", "with --leg-model: the leg rules too (report leg-like segments near moving people), not only the scores", &legs.add_legs);
  lookout::tools::AddSwitch(opts, "scan-matching", "the pipeline corrects each scan's pose against the map first (scan matcher)", &scan_matching);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "bench grid [options]", opts, vm)) return 0;
  try {
    sim.scenario = ds::ParseScenarioKind(scenario);
    sim.Validate();
    g.Validate();
    if (repeat < 1) throw std::invalid_argument("--repeat must be >= 1");
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  if (!leg_model_path.empty()) legs.model = std::make_shared<const lg::LegModel>(lg::LoadLegModel(leg_model_path));
  std::vector<lookout::LaserScan> scans;
  for (auto& s : ds::Simulate(sim)) scans.push_back(std::move(s.scan));
  const double rss_before = PeakRssMiB();

  // Each measurement is repeated `repeat` times, interleaved, on fresh grids; the best
  // time of each counts, so that load from other processes touches all three alike.
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  std::unique_ptr<lg::LaserPipeline> grid;  // the first run's, for its memory figures
  int64_t cells = 0, objects = 0, bare_cells = 0, queued = 0, jumped = 0, matched = 0;
  double huge_alone_mib = 0;
  double ours_s = 1e300, grid_s = 1e300, bare_s = 1e300, rss_ours = 0, huge_mib = 0, bare_mib = 0;
  double legs_s = 1e300;
  int64_t legs_objects = 0, legs_added = 0, segments = 0;
  for (int rep = 0; rep < repeat; ++rep) {
    if (legs.model) {
      // The same pipeline with the person-likeness stage on.
      lg::LaserPipelineOptions pipeline_options;
      pipeline_options.grid = g;
      pipeline_options.objects = m;
      pipeline_options.scan_matching = scan_matching;
      pipeline_options.legs = legs;
      lg::LaserPipeline pipeline(pipeline_options);
      legs_objects = legs_added = segments = 0;
      const auto t0 = Clock::now();
      for (const auto& s : scans) {
        legs_objects += static_cast<int64_t>(pipeline.Process(s).objects.size());
        legs_added += pipeline.legs_added();
        segments += static_cast<int64_t>(pipeline.segments().size());
      }
      legs_s = std::min(legs_s, seconds(t0));
    }
    {
      lg::LaserPipelineOptions pipeline_options;
      pipeline_options.grid = g;
      pipeline_options.objects = m;
      pipeline_options.scan_matching = scan_matching;
      auto pipeline = std::make_unique<lg::LaserPipeline>(pipeline_options);
      cells = objects = queued = jumped = matched = 0;
      const auto t0 = Clock::now();
      for (const auto& s : scans) {
        objects += static_cast<int64_t>(pipeline->Process(s).objects.size());
        const lg::ScanInsertStats& st = pipeline->insert_stats();
        cells += st.cells_visited;
        queued += st.cells_queued;
        jumped += st.tiles_jumped;
        matched += pipeline->match().matched;
      }
      ours_s = std::min(ours_s, seconds(t0));
      if (rep == 0) {
        rss_ours = PeakRssMiB();
        huge_mib = AnonHugePagesMiB();
        grid = std::move(pipeline);
      }
    }
    {
      // The grid alone (InsertScan only): the rest of the pipeline is the detector.
      lg::OccupancyGrid alone(g);
      const auto t2 = Clock::now();
      for (const auto& s : scans) alone.InsertScan(s);
      grid_s = std::min(grid_s, seconds(t2));
      if (rep == 0) huge_alone_mib = AnonHugePagesMiB() - huge_mib;
    }
    {
      lg::BareLogOddsGrid bare(g);
      bare_cells = 0;
      const auto t1 = Clock::now();
      for (const auto& s : scans) bare_cells += bare.InsertScan(s);
      bare_s = std::min(bare_s, seconds(t1));
      bare_mib = bare.Bytes() / 1048576.0;
    }
  }

  const double n = static_cast<double>(scans.size());
  const double ours = n / ours_s, ceiling = n / bare_s;
  std::cout << std::fixed << std::setprecision(1)
            << "log: simulated '" << scenario << "' scenario, " << scans.size() << " scans x "
            << (scans.empty() ? 0 : scans[0].ranges.size()) << " beams; grid " << g.width_m << " x "
            << g.height_m << " m at " << g.resolution_m * 100 << " cm, J = " << g.history_scans << ", one thread\n"
            << "pipeline (" << (scan_matching ? "scan matching (" + std::to_string(matched) + " scans matched), " : std::string("no scan matching, "))
            << "grid, counters, Eq. 3, filter, clusters): " << ours << " scans/s  ("
            << std::setprecision(2) << cells / n / 1e6 << " M cells/scan, " << ours_s * 1e9 / cells
            << " ns/cell, " << objects / n << " objects/scan)\n"
            << (legs.model ? "pipeline with person-likeness (" + leg_model_path + (legs.add_legs ? ", leg rules on" : ", scores only") + "): " : std::string())
            << (legs.model ? (std::ostringstream() << std::fixed << std::setprecision(1) << n / legs_s << " scans/s  ("
                                                   << std::setprecision(2) << segments / n << " segments/scan, "
                                                   << legs_objects / n << " objects/scan, " << legs_added / n
                                                   << " added by the leg rules; ratio to the pipeline without: "
                                                   << ours_s / legs_s << ")\n").str()
                           : std::string())
            << "walk: " << 100.0 * queued / std::max<int64_t>(cells, 1)
            << "% of the cells crossed updated (the rest at the lower clamp), "
            << std::setprecision(0) << jumped / n << " tiles wholly at the clamp jumped per scan\n"
            << std::setprecision(1) << "grid alone (InsertScan only): " << n / grid_s
            << " scans/s  (" << std::setprecision(2) << grid_s * 1e9 / cells << " ns/cell; detection "
            << (ours_s > grid_s ? std::to_string(static_cast<int>(100.0 * (ours_s - grid_s) / ours_s)) + "%"
                                : std::string("not resolvable: the grid alone ran slower"))
            << " of the pipeline)\n"
            << std::setprecision(1) << "ceiling (bare Bresenham log-odds, dense int16): " << ceiling
            << " scans/s  (" << std::setprecision(2) << bare_cells / n / 1e6 << " M cells/scan, "
            << bare_s * 1e9 / bare_cells << " ns/cell)\n"
            << "ratio pipeline / ceiling: " << ours / ceiling << "\n"
            << "allocated cells: " << grid->grid().AllocatedCells() << " (" << grid->grid().AllocatedTiles()
            << " tiles), bytes per allocated cell: " << static_cast<double>(grid->grid().BytesAllocated()) / grid->grid().AllocatedCells()
            << ", grid heap " << std::setprecision(1) << grid->grid().BytesAllocated() / 1048576.0 << " MiB\n"
            << "peak RSS: " << rss_before << " MiB after simulating, " << rss_ours
            << " MiB after the pipeline (before the ceiling's dense "
            << bare_mib << " MiB array); grid tiles reserved "
            << grid->grid().BytesReserved() / 1048576.0 << " MiB, on huge pages (whole process) "
            << huge_mib << " MiB (+" << huge_alone_mib << " MiB with the second grid)\n";
  return 0;
}
