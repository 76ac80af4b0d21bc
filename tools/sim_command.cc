// `lookout sim`: simulates a scenario (datasets/scenario.h) with a UTM-30LX and writes a
// CARMEN ROBOTLASER1 log and its ground-truth CSV.
#include <filesystem>
#include <iostream>

#include "datasets/laser_log_writer.h"
#include "datasets/simulator.h"
#include "tools/command.h"

LOOKOUT_COMMAND(Sim, "sim", "simulate a laser scenario: CARMEN log + ground-truth CSV") {
  namespace po = lookout::tools::po;
  namespace ds = lookout::datasets;
  std::string scenario, out;
  ds::SimulatorOptions o;
  bool plain = false;
  po::options_description opts("options");
  opts.add_options()
      ("scenario", po::value(&scenario)->required(), "static | moving | crowded | loop")
      ("out", po::value(&out)->required(), "DIR: output folder (created)")
      ("seed", lookout::tools::Defaulted(&o.seed), "random seed (noise, crowded paths)")
      ("duration", lookout::tools::Defaulted(&o.duration_s), "length of the log [s] (0: the scenario's own)")
      ("range-noise", lookout::tools::Defaulted(&o.laser.range_noise_m), "range noise std dev [m]")
      ("dropout", lookout::tools::Defaulted(&o.laser.dropout), "probability of an invalid reading")
      ("odom-noise-trans", lookout::tools::Defaulted(&o.odometry_noise_translation), "odometry error std dev per metre driven [m/m]")
      ("odom-noise-rot", lookout::tools::Defaulted(&o.odometry_noise_rotation), "odometry error std dev per angle turned [deg/deg]")
      ("min-visible-beams", lookout::tools::Defaulted(&o.min_visible_beams), "beams on a person to list it in the ground truth [beams]")
      ;
  lookout::tools::AddSwitch(opts, "plain", "write DIR/NAME.robotlaser1.log instead of .log.gz", &plain);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "sim --scenario static|moving|crowded|loop --out DIR [options]", opts, vm))
    return 0;
  try {
    o.scenario = ds::ParseScenarioKind(scenario);
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  const auto scans = ds::Simulate(o);
  std::vector<lookout::LaserScan> laser;
  laser.reserve(scans.size());
  size_t rows = 0;
  for (const auto& s : scans) {
    laser.push_back(s.scan);
    rows += s.people.size();
  }
  const std::filesystem::path dir(out);
  const std::string name = ds::ScenarioName(o.scenario);
  const auto log = dir / (name + (plain ? ".robotlaser1.log" : ".robotlaser1.log.gz"));
  const auto gt = dir / (name + ".gt.csv");
  ds::WriteRobotLaser1Log(log, laser, !plain,
                          "lookout sim --scenario " + name + " --seed " + std::to_string(o.seed) +
                              " (UTM-30LX model, ground truth in " + gt.filename().string() + ")");
  ds::WriteGroundTruthCsv(gt, scans);
  std::cout << "scenario " << name << ": " << scans.size() << " scans, " << rows
            << " ground-truth rows\n"
            << log.string() << "\n"
            << gt.string() << "\n";
  return 0;
}
