#include "detect/devices/emulation/emulator_port.h"

#include <stdexcept>
#include <utility>

namespace lookout::devices {

EmulatorPort::EmulatorPort(std::string owner, std::string link_path, std::mutex* mu)
    : owner_(std::move(owner)), link_path_(std::move(link_path)), mu_(mu) {}

EmulatorPort::~EmulatorPort() { Stop(); }

void EmulatorPort::Start(const std::function<void()>& on_open, std::function<void()> serve) {
  if (running_) return;
  PseudoTerminal pty = OpenPseudoTerminal(owner_, link_path_);
  {
    std::lock_guard lock(*mu_);
    pty_ = std::move(pty);
    if (on_open) on_open();
  }
  stop_ = false;
  running_ = true;
  thread_ = std::thread(std::move(serve));
}

void EmulatorPort::Stop() {
  if (!running_) return;
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  running_ = false;
  std::lock_guard lock(*mu_);
  ClosePseudoTerminal(&pty_, link_path_);
}

std::string EmulatorPort::slave_path() const {
  std::lock_guard lock(*mu_);
  return pty_.slave_path;
}

void EmulatorPort::Unplug(const std::function<void()>& on_unplug) {
  if (pty_.master_fd < 0) return;
  std::lock_guard lock(*mu_);
  ClosePseudoTerminal(&pty_, link_path_);
  if (on_unplug) on_unplug();
}

bool EmulatorPort::Replug(const std::function<void()>& on_open) {
  PseudoTerminal pty;
  try {
    pty = OpenPseudoTerminal(owner_, link_path_);
  } catch (const std::runtime_error&) {
    return false;  // e.g. the link's folder is gone for now
  }
  std::lock_guard lock(*mu_);
  pty_ = std::move(pty);
  if (on_open) on_open();
  return true;
}

}  // namespace lookout::devices
