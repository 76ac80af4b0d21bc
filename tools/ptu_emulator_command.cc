// `lookout ptu-emulator`: an emulated PTU-D46 on a pseudo-terminal, for demos and for
// driving the runtime without hardware.
#include <iostream>

#include "detect/devices/emulation/ptu_emulator.h"
#include "tools/command.h"
#include "tools/emulator_serve.h"

LOOKOUT_COMMAND(PtuEmulator, "ptu-emulator", "emulate a PTU-D46 on a pseudo-terminal") {
  namespace po = lookout::tools::po;
  namespace lp = lookout::devices;
  lp::PtuEmulatorOptions o;
  std::string path_file;
  double duration = 0;
  po::options_description opts("options");
  opts.add_options()
      ("link", po::value(&o.link_path), "PATH: create this symlink to the pseudo-terminal")
      ("path-file", po::value(&path_file), "FILE: write the pseudo-terminal's path to this file")
      ("resolution", lookout::tools::Defaulted(&o.resolution_arcsec), "angle of one step [arcsec] (PR)")
      ("speed", lookout::tools::Defaulted(&o.pan.speed), "pan speed [steps/s] (PS)")
      ("acceleration", lookout::tools::Defaulted(&o.pan.acceleration), "pan acceleration [steps/s^2] (PA)")
      ("pan-min", lookout::tools::Defaulted(&o.pan.min_steps), "pan limit [steps] (PN)")
      ("pan-max", lookout::tools::Defaulted(&o.pan.max_steps), "pan limit [steps] (PX)")
      ("duration", po::value(&duration)->default_value(0), "how long to run [s] (0: until SIGINT/SIGTERM)");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "ptu-emulator [options]", opts, vm)) return 0;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  if (duration < 0) throw lookout::tools::UsageError("--duration must be >= 0");
  lp::PtuEmulator emu(o);
  emu.Start();
  lookout::tools::AnnounceAndServe(emu.slave_path(), path_file, duration);
  emu.Stop();
  std::cerr << "ptu-emulator: " << emu.commands() << " commands\n";
  return 0;
}
