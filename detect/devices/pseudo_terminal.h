// The pseudo-terminal pair behind the instrument emulators (PtuEmulator, HokuyoEmulator):
// a client opens the slave side as it would the real unit's serial device, the emulator
// serves the master side.
//
// Open: posix_openpt / grantpt / unlockpt / ptsname; the slave in raw mode (no line
// editing, no echo by the terminal, no CR/LF translation: any echo is the protocol's), and
// kept open by the emulator so that the master never sees a hang-up between clients; the
// master non-blocking; optionally a symlink to the slave (a stable path across restarts).
#pragma once

#include <string>

namespace lookout::devices {

struct PseudoTerminal {
  int master_fd = -1;
  int slave_fd = -1;
  std::string slave_path;
};

// Throws std::runtime_error "<owner>: what failed: why" (nothing is left open).
PseudoTerminal OpenPseudoTerminal(const std::string& owner, const std::string& link_path);

// Removes link_path if it still points at this slave (a newer emulator may own it now)
// and closes both sides; `pty` is reset to closed.
void ClosePseudoTerminal(PseudoTerminal* pty, const std::string& link_path);

}  // namespace lookout::devices
