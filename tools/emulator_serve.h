// What the emulator commands (`ptu-emulator`, `laser-emulator`) share once their emulator
// runs: say where it is, then serve until told to stop.
#pragma once

#include <string>

namespace lookout::tools {

// Prints `slave_path` on stdout (and writes it to `path_file` when not empty, atomically),
// then returns after `duration_s` seconds (0: no limit) or at SIGINT / SIGTERM, whichever
// comes first. The emulator serves from its own thread meanwhile.
void AnnounceAndServe(const std::string& slave_path, const std::string& path_file, double duration_s);

}  // namespace lookout::tools
