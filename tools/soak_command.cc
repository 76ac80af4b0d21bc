// `lookout soak`: the robot loop on faulty emulated devices for hours of simulated time
// (tools/run/soak_session.h). Prints the report (JSON) on stdout, writes it with --json,
// and exits 1 when a criterion failed.
#include <iostream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/progress.h"
#include "datasets/scenario.h"
#include "tools/command.h"
#include "tools/run/soak_session.h"

namespace {
std::vector<std::string> Words(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string w; std::getline(in, w, ',');)
    if (!w.empty()) out.push_back(w);
  return out;
}
}  // namespace

LOOKOUT_COMMAND(Soak, "soak",
                "run the robot loop on faulty emulated laser and PTU for hours of simulated time") {
  namespace po = lookout::tools::po;
  namespace lr = lookout::run;
  namespace ld = lookout::devices;
  lr::SoakOptions o;
  double hours = o.simulated_s / 3600;
  std::string scenario = "static", compute = lr::ToString(o.compute_time), kinds = "silence,garbage,partial,checksum,disconnect,slow",
              devices = "laser,ptu", json;
  bool pause = false;
  po::options_description opts("options");
  opts.add_options()
      ("hours-simulated", lookout::tools::Defaulted(&hours), "simulated time to run [h]")
      ("time-scale", lookout::tools::Defaulted(&o.time_scale),
       "simulated seconds per real second (timeouts and intervals are divided by it)")
      ("fault-every-s", lookout::tools::Defaulted(&o.faults.every_s), "a fault starts every this long [s]")
      ("fault-first-s", lookout::tools::Defaulted(&o.faults.first_s), "the first fault's start [s]")
      ("fault-min-s", lookout::tools::Defaulted(&o.faults.min_duration_s), "shortest fault [s]")
      ("fault-max-s", lookout::tools::Defaulted(&o.faults.max_duration_s), "longest fault [s] (< --fault-every-s)")
      ("slow-min-s", lookout::tools::Defaulted(&o.faults.min_delay_s), "slow replies: least delay [s]")
      ("slow-max-s", lookout::tools::Defaulted(&o.faults.max_delay_s), "slow replies: most delay [s]")
      ("faults", po::value(&kinds)->default_value(kinds),
       "fault kinds, comma-separated: silence,garbage,partial,checksum,disconnect,slow")
      ("fault-devices", po::value(&devices)->default_value(devices), "faulty devices: laser,ptu")
      ("seed", lookout::tools::Defaulted(&o.faults.seed), "fault schedule seed")
      ("scenario", po::value(&scenario)->default_value(scenario),
       "the laser's scenes, replayed in a loop: static | moving | crowded | loop")
      ("laser-cluster", lookout::tools::Defaulted(&o.laser_cluster), "laser steps per range (MD cluster count)")
      ("laser-timeout-ms", lookout::tools::Defaulted(&o.laser_timeout_ms), "laser driver timeout, simulated [ms]")
      ("laser-reconnect-ms", lookout::tools::Defaulted(&o.laser_reconnect_interval_ms),
       "laser driver reconnect interval, simulated [ms]")
      ("ptu-timeout-ms", lookout::tools::Defaulted(&o.ptu_timeout_ms), "PTU driver timeout, simulated [ms]")
      ("ptu-reconnect-ms", lookout::tools::Defaulted(&o.ptu_reconnect_interval_ms),
       "PTU driver reconnect interval, simulated [ms]")
      ("max-rss-increase", lookout::tools::Defaulted(&o.max_rss_growth),
       "largest allowed increase of resident memory from the first hour to the end, a fraction")
      ("compute-time", po::value(&compute)->default_value(compute),
       "how simulated time runs while the loop computes: real (this computer's speed, about every scan "
       "handled) | scaled (time-scale times faster: the loop skips scans; fastest) | paused")
      ("transit-cap-real-s", lookout::tools::Defaulted(&o.transit_cap_real_s),
       "bytes on their way hold simulated time at most this long in real time, then count as lost [s]")
      ("json", po::value(&json), "FILE: the report, one JSON document");
  lookout::tools::AddSwitch(opts, "pause-while-computing", "the same as --compute-time paused", &pause);
  lookout::tools::AddSwitch(opts, "quiet", "no progress line");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(
          argc, argv, "soak [--hours-simulated H] [--time-scale X] [--fault-every-s S] [--json FILE]", opts, vm))
    return 0;
  try {
    o.simulated_s = hours * 3600;
    o.compute_time = pause ? lr::SoakOptions::ComputeTime::kPaused : lr::ParseComputeTime(compute);
    o.scenario = lookout::datasets::ParseScenarioKind(scenario);
    o.faults.kinds.clear();
    for (const auto& w : Words(kinds)) o.faults.kinds.push_back(ld::ParseFaultKind(w));
    o.faults.devices.clear();
    for (const auto& w : Words(devices)) {
      if (w == "laser") o.faults.devices.push_back(ld::FaultDevice::kLaser);
      else if (w == "ptu") o.faults.devices.push_back(ld::FaultDevice::kPtu);
      else throw std::invalid_argument("--fault-devices: '" + w + "' is not laser or ptu");
    }
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  lookout::ConsoleProgress console(!vm["quiet"].as<bool>());
  const lr::SoakReport r = lr::RunSoak(o, console.Callback());
  console.Finish();
  const std::string text = r.ToJson().dump(2) + "\n";
  if (!json.empty()) lookout::WriteFileAtomically(json, text);
  std::cout << text;
  for (const auto& f : r.failures) std::cerr << "soak: FAILED: " << f << "\n";
  return r.passed() ? 0 : 1;
}
