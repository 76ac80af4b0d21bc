// `lookout laser-emulator`: an emulated Hokuyo UTM-30LX on a pseudo-terminal, serving the
// simulator's scans (datasets/simulator.h), for demos and for driving the runtime's
// `hokuyo` laser source without hardware.
//
// The scenario advances one simulated scan per scan served (so at the sensor's 40 Hz
// while a client streams with MD) and starts over when it ends, so the emulator serves
// for as long as it runs. The served ranges are the simulator's (its 1081 beams over
// 270 deg match the UTM-30LX's steps 0..1080 one to one); the poses are not sent, as a
// real laser knows none.
#include <iostream>
#include <memory>

#include "datasets/simulator.h"
#include "detect/devices/emulation/hokuyo_emulator.h"
#include "tools/command.h"
#include "tools/emulator_serve.h"

LOOKOUT_COMMAND(LaserEmulator, "laser-emulator",
                "emulate a Hokuyo UTM-30LX (SCIP 2.0) serving simulated scans on a pseudo-terminal") {
  namespace po = lookout::tools::po;
  namespace lp = lookout::devices;
  namespace ds = lookout::datasets;
  lp::HokuyoEmulatorOptions o;
  ds::SimulatorOptions sim;
  std::string scenario, path_file;
  double duration = 0;
  bool silent = false;
  int corrupt_every = 0;
  po::options_description opts("options");
  opts.add_options()
      ("scenario", po::value(&scenario)->default_value("moving"), "simulated scenario: static | moving | crowded | loop")
      ("seed", lookout::tools::Defaulted(&sim.seed), "simulator seed")
      ("link", po::value(&o.link_path), "PATH: create this symlink to the pseudo-terminal")
      ("path-file", po::value(&path_file), "FILE: write the pseudo-terminal's path to this file")
      ("duration", po::value(&duration)->default_value(0), "how long to run [s] (0: until SIGINT/SIGTERM)")
      ("corrupt-every", po::value(&corrupt_every)->default_value(0),
       "give every N-th scan data line a wrong sum (0: never)");
  lookout::tools::AddSwitch(opts, "silent", "answer nothing (a dead sensor, to test timeouts)", &silent);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(
          argc, argv,
          "laser-emulator [--scenario static|moving|crowded|loop] [--seed N] [--link PATH] "
          "[--duration SECONDS] [--silent]",
          opts, vm))
    return 0;
  try {
    sim.scenario = ds::ParseScenarioKind(scenario);
    sim.Validate();
    o.scan_rate_hz = sim.laser.rate_hz;
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  if (duration < 0) throw lookout::tools::UsageError("--duration must be >= 0");
  if (corrupt_every < 0) throw lookout::tools::UsageError("--corrupt-every must be >= 0");

  // Called from the emulator's thread only (under its lock), so no locking here.
  auto simulator = std::make_shared<ds::Simulator>(sim);
  auto laps = std::make_shared<long>(0);
  o.source = [simulator, sim, laps](double, lookout::LaserScan* out) mutable {
    ds::SimulatedScan s;
    if (!simulator->Next(&s)) {
      *simulator = ds::Simulator(sim);  // the scenario ended: start over
      ++*laps;
      if (!simulator->Next(&s)) return false;
    }
    *out = std::move(s.scan);
    return true;
  };
  lp::HokuyoEmulator emu(o);
  emu.SetSilent(silent);
  emu.SetCorruptEvery(corrupt_every);
  emu.Start();
  lookout::tools::AnnounceAndServe(emu.slave_path(), path_file, duration);
  emu.Stop();
  std::cerr << "laser-emulator: " << emu.commands() << " commands, " << emu.scans_sent()
            << " scans, " << emu.scans_dropped() << " dropped, " << *laps << " scenario restarts\n";
  return 0;
}
