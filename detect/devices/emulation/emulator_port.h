// The serving side that the instrument emulators (PtuEmulator, HokuyoEmulator) share: the
// pseudo-terminal a client opens as the unit's serial device, the thread that serves it,
// and the unplug / replug of the disconnect fault. The emulator keeps its protocol and its
// lock; the port takes that lock around every change of the terminal, so that a reader of
// slave_path() never sees one half made.
//
// Threads: Start() and Stop() from the owner's thread; master_fd(), Unplug() and Replug()
// from the serving thread only (the one writer of the terminal while it runs).
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "detect/devices/pseudo_terminal.h"

namespace lookout::devices {

class EmulatorPort {
 public:
  // owner names the emulator in errors ("PTU emulator"); link_path, when not empty, is a
  // symlink kept pointing at the current slave; mu is the emulator's lock, which must
  // outlive the port.
  EmulatorPort(std::string owner, std::string link_path, std::mutex* mu);
  ~EmulatorPort();  // Stop()
  EmulatorPort(const EmulatorPort&) = delete;
  EmulatorPort& operator=(const EmulatorPort&) = delete;

  // Opens the terminal, runs on_open under the lock (the unit's power-up state), then
  // serve on a new thread; serve loops until stopping(). Throws std::runtime_error naming
  // the owner when the terminal cannot be opened, and then starts nothing. Does nothing
  // while running.
  void Start(const std::function<void()>& on_open, std::function<void()> serve);
  // Asks serve to return, joins it, then closes the terminal and removes the link (if it
  // still points at this terminal). Does nothing when not running.
  void Stop();
  bool running() const { return running_; }
  bool stopping() const { return stop_; }

  // The master side that serve reads and writes; -1 while unplugged.
  int master_fd() const { return pty_.master_fd; }
  // The slave device (e.g. /dev/pts/5) of the terminal opened last: empty before the
  // first Start(), and kept after Stop() or Unplug() (the link is what goes away). Takes
  // the lock.
  std::string slave_path() const;

  // The disconnect fault: closes the terminal (the client's reads fail) and runs
  // on_unplug under the lock. Does nothing when already unplugged.
  void Unplug(const std::function<void()>& on_unplug);
  // After the fault: a new terminal behind the same link, then on_open under the lock.
  // Returns false, opening nothing, when the terminal cannot be opened yet (serve tries
  // again on its next turn).
  bool Replug(const std::function<void()>& on_open);

 private:
  const std::string owner_;
  const std::string link_path_;
  std::mutex* const mu_;
  PseudoTerminal pty_;  // the slave side is kept open: no hang-up between clients
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace lookout::devices
