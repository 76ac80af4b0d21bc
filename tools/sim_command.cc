// `lookout sim`: simulates a scenario (datasets/scenario.h) with a UTM-30LX, or adds
// walkers to a real log (--log, datasets/walker_injector.h), and writes a CARMEN
// ROBOTLASER1 log and its ground-truth CSV.
#include <cstring>
#include <filesystem>
#include <iostream>

#include "datasets/laser_log_writer.h"
#include "datasets/laser_log_reader.h"
#include "datasets/simulator.h"
#include "datasets/walker_injector.h"
#include "tools/command.h"

LOOKOUT_COMMAND(Sim, "sim", "simulate a laser scenario, or add walkers to a real log: CARMEN log + ground-truth CSV") {
  namespace po = lookout::tools::po;
  namespace ds = lookout::datasets;
  std::string scenario, out, log_path;
  ds::SimulatorOptions o;
  ds::WalkerInjectionOptions w;
  bool plain = false;
  po::options_description opts("options");
  opts.add_options()
      ("scenario", po::value(&scenario), "static | moving | crowded | loop (or --log)")
      ("log", po::value(&log_path), "FILE: add walkers to this real log instead (any format track reads): its own ghosts, labelled people")
      ("out", po::value(&out)->required(), "DIR: output folder (created)")
      ("seed", lookout::tools::Defaulted(&o.seed), "random seed (noise, crowded paths)")
      ("duration", lookout::tools::Defaulted(&o.duration_s), "length of the log [s] (0: the scenario's own)")
      ("range-noise", lookout::tools::Defaulted(&o.laser.range_noise_m), "range noise std dev [m]")
      ("dropout", lookout::tools::Defaulted(&o.laser.dropout), "probability of an invalid reading")
      ("odom-noise-trans", lookout::tools::Defaulted(&o.odometry_noise_translation), "odometry error std dev per metre driven [m/m]")
      ("odom-noise-rot", lookout::tools::Defaulted(&o.odometry_noise_rotation), "odometry error std dev per angle turned [deg/deg]")
      ("min-visible-beams", lookout::tools::Defaulted(&o.min_visible_beams), "beams on a person to list it in the ground truth [beams]")
      ("walkers", lookout::tools::Defaulted(&w.walkers), "--log: walkers along the robot's path")
      ("min-speed", lookout::tools::Defaulted(&w.min_speed_mps), "--log: slowest walker [m/s]")
      ("max-speed", lookout::tools::Defaulted(&w.max_speed_mps), "--log: fastest walker [m/s]")
      ("min-offset", lookout::tools::Defaulted(&w.min_offset_m), "--log: nearest a walker's line is to the robot's path [m]")
      ("max-offset", lookout::tools::Defaulted(&w.max_offset_m), "--log: farthest [m]")
      ("gait-cycle", lookout::tools::Defaulted(&w.gait_cycle_m), "--log: a walker's travel per gait cycle (two steps) [m]")
      ("stance-fraction", lookout::tools::Defaulted(&w.stance_fraction), "--log: the part of a gait cycle a leg stands still")
      ;
  lookout::tools::AddSwitch(opts, "plain", "write DIR/NAME.robotlaser1.log instead of .log.gz", &plain);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "sim --scenario static|moving|crowded|loop --out DIR [options]\n       lookout sim --log FILE --out DIR [--walkers N] [options]", opts, vm))
    return 0;
  if (scenario.empty() == log_path.empty())
    throw lookout::tools::UsageError("give one of --scenario and --log");
  std::vector<ds::SimulatedScan> scans;
  std::string name, comment;
  if (!log_path.empty()) {
    // The walkers share the simulated ones' seed, range noise and visibility.
    w.seed = o.seed;
    w.range_noise_m = o.laser.range_noise_m;
    w.min_visible_beams = o.min_visible_beams;
    try {
      w.Validate();
    } catch (const std::invalid_argument& e) {
      throw lookout::tools::UsageError(e.what());
    }
    const ds::LaserLog real = ds::ReadLaserLog(log_path);
    if (real.report.skipped > 0) std::cerr << log_path << ": " << real.report.Summary() << "\n";
    try {
      scans = ds::InjectWalkers(real.scans, w);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(log_path + ": " + e.what());
    }
    name = std::filesystem::path(log_path).filename().string();
    for (const char* ext : {".gz", ".log", ".robotlaser1", ".bag", ".dat"})
      if (name.size() > std::strlen(ext) && name.ends_with(ext)) name.resize(name.size() - std::strlen(ext));
    name += "_walkers";
    comment = "lookout sim --log " + std::filesystem::path(log_path).filename().string() + " --walkers " +
              std::to_string(w.walkers) + " --seed " + std::to_string(o.seed);
  } else {
    try {
      o.scenario = ds::ParseScenarioKind(scenario);
      o.Validate();
    } catch (const std::invalid_argument& e) {
      throw lookout::tools::UsageError(e.what());
    }
    scans = ds::Simulate(o);
    name = ds::ScenarioName(o.scenario);
    comment = "lookout sim --scenario " + name + " --seed " + std::to_string(o.seed) + " (UTM-30LX model";
  }
  std::vector<lookout::LaserScan> laser;
  laser.reserve(scans.size());
  size_t rows = 0;
  for (const auto& s : scans) {
    laser.push_back(s.scan);
    rows += s.people.size();
  }
  const std::filesystem::path dir(out);
  const auto log = dir / (name + (plain ? ".robotlaser1.log" : ".robotlaser1.log.gz"));
  const auto gt = dir / (name + ".gt.csv");
  ds::WriteRobotLaser1Log(log, laser, !plain,
                          comment + (log_path.empty() ? ", " : " (") + "ground truth in " + gt.filename().string() + ")");
  ds::WriteGroundTruthCsv(gt, scans);
  std::cout << (log_path.empty() ? "scenario " : "") << name << ": " << scans.size() << " scans, " << rows
            << " ground-truth rows\n"
            << log.string() << "\n"
            << gt.string() << "\n";
  return 0;
}
