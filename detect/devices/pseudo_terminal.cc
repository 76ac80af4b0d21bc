#include "detect/devices/pseudo_terminal.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace lookout::devices {

PseudoTerminal OpenPseudoTerminal(const std::string& owner, const std::string& link_path) {
  const int m = posix_openpt(O_RDWR | O_NOCTTY);
  if (m < 0) throw std::runtime_error(owner + ": posix_openpt: " + std::strerror(errno));
  if (grantpt(m) != 0 || unlockpt(m) != 0) {
    const std::string why = std::strerror(errno);
    close(m);
    throw std::runtime_error(owner + ": grantpt/unlockpt: " + why);
  }
  const char* name = ptsname(m);
  if (!name) {
    close(m);
    throw std::runtime_error(owner + ": ptsname failed");
  }
  const std::string path = name;
  const int s = open(path.c_str(), O_RDWR | O_NOCTTY);
  if (s < 0) {
    const std::string why = std::strerror(errno);
    close(m);
    throw std::runtime_error(owner + ": cannot open " + path + ": " + why);
  }
  termios tio{};
  tcgetattr(s, &tio);
  cfmakeraw(&tio);
  tcsetattr(s, TCSANOW, &tio);
  fcntl(m, F_SETFL, fcntl(m, F_GETFL) | O_NONBLOCK);
  if (!link_path.empty()) {
    std::error_code ec;
    std::filesystem::remove(link_path, ec);
    std::filesystem::create_symlink(path, link_path, ec);
    if (ec) {
      close(s);
      close(m);
      throw std::runtime_error(owner + ": cannot link " + link_path + ": " + ec.message());
    }
  }
  return {m, s, path};
}

void ClosePseudoTerminal(PseudoTerminal* pty, const std::string& link_path) {
  if (!link_path.empty()) {
    std::error_code ec;
    if (std::filesystem::is_symlink(link_path, ec) &&
        std::filesystem::read_symlink(link_path, ec) == pty->slave_path)
      std::filesystem::remove(link_path, ec);
  }
  if (pty->master_fd >= 0) close(pty->master_fd);
  if (pty->slave_fd >= 0) close(pty->slave_fd);
  pty->master_fd = pty->slave_fd = -1;
}

}  // namespace lookout::devices
