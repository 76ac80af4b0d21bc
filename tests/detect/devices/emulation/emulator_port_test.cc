#include "detect/devices/emulation/emulator_port.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

namespace lookout::devices {
namespace {

namespace fs = std::filesystem;

// A unique folder under the temp dir, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("emulator_port_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

// Writes `text` into the slave at `path` and reads the answer back (up to 2 s).
std::string RoundTrip(const std::string& path, const std::string& text) {
  const int fd = open(path.c_str(), O_RDWR | O_NOCTTY);
  if (fd < 0) return "<open failed>";
  if (write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
    close(fd);
    return "<write failed>";
  }
  std::string got;
  char buf[64];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (got.size() < text.size() && std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) > 0 && (p.revents & POLLIN)) {
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n > 0) got.append(buf, static_cast<size_t>(n));
    }
  }
  close(fd);
  return got;
}

// An echo server on the port's master: what a real emulator's serve loop reduces to.
// each_turn runs first on every turn (a test's fault steps: Unplug, Replug).
void Echo(EmulatorPort* port, const std::function<void()>& each_turn = {}) {
  char buf[64];
  while (!port->stopping()) {
    if (each_turn) each_turn();
    const int fd = port->master_fd();
    if (fd < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 2) > 0 && (p.revents & POLLIN)) {
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n > 0) (void)!write(fd, buf, static_cast<size_t>(n));
    }
  }
}

TEST(EmulatorPortTest, ServesBehindTheLinkAndStopRemovesIt) {
  TempDir dir;
  const std::string link = (dir.path / "ttyEMU").string();
  std::mutex mu;
  EmulatorPort port("Test emulator", link, &mu);
  EXPECT_FALSE(port.running());
  EXPECT_EQ(port.slave_path(), "");
  int opened = 0;
  port.Start([&] { ++opened; }, [&] { Echo(&port); });
  ASSERT_TRUE(port.running());
  EXPECT_EQ(opened, 1);
  EXPECT_FALSE(port.slave_path().empty());
  ASSERT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link).string(), port.slave_path());
  EXPECT_EQ(RoundTrip(link, "PP "), "PP ");

  port.Start([&] { ++opened; }, [] {});  // already running: nothing happens
  EXPECT_EQ(opened, 1);

  port.Stop();
  EXPECT_FALSE(port.running());
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));
  port.Stop();  // not running: nothing happens
}

TEST(EmulatorPortTest, UnplugThenReplugPutsANewTerminalBehindTheSameLink) {
  TempDir dir;
  const std::string link = (dir.path / "ttyEMU").string();
  std::mutex mu;
  EmulatorPort port("Test emulator", link, &mu);
  std::atomic<int> phase{0};  // 0 serve, 1 unplug asked, 2 unplugged, 3 replug asked, 4 back
  int unplugged = 0, replugged = 0;
  port.Start({}, [&] {
    Echo(&port, [&] {
      if (phase == 1) {
        port.Unplug([&] { ++unplugged; });
        port.Unplug([&] { ++unplugged; });  // already unplugged: nothing happens
        phase = 2;
      } else if (phase == 3) {
        if (port.Replug([&] { ++replugged; })) phase = 4;
      }
    });
  });
  EXPECT_EQ(RoundTrip(link, "before"), "before");
  phase = 1;
  while (phase != 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(unplugged, 1);
  EXPECT_EQ(port.master_fd(), -1);
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));  // the client's device is gone
  phase = 3;
  while (phase != 4) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(replugged, 1);
  EXPECT_GE(port.master_fd(), 0);
  ASSERT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link).string(), port.slave_path());
  EXPECT_EQ(RoundTrip(link, "after"), "after");  // the client reopens the same path
  port.Stop();
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));
}

TEST(EmulatorPortTest, ReplugFailsQuietlyWhileTheLinksFolderIsGone) {
  TempDir dir;
  const fs::path folder = dir.path / "dev";
  fs::create_directories(folder);
  const std::string link = (folder / "ttyEMU").string();
  std::mutex mu;
  EmulatorPort port("Test emulator", link, &mu);
  std::atomic<int> phase{0};
  std::atomic<bool> first_replug{true}, second_replug{false};
  port.Start({}, [&] {
    Echo(&port, [&] {
      if (phase == 1) {
        port.Unplug({});
        phase = 2;
      } else if (phase == 3) {
        first_replug = port.Replug({});
        phase = 4;
      } else if (phase == 5) {
        second_replug = port.Replug({});
        phase = 6;
      }
    });
  });
  phase = 1;
  while (phase != 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  fs::remove_all(folder);
  phase = 3;
  while (phase != 4) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_FALSE(first_replug);  // nowhere to put the link: serve tries again later
  EXPECT_EQ(port.master_fd(), -1);
  fs::create_directories(folder);
  phase = 5;
  while (phase != 6) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_TRUE(second_replug);
  EXPECT_TRUE(fs::is_symlink(link));
  port.Stop();
}

TEST(EmulatorPortTest, StartThatCannotOpenThrowsNamingTheOwnerAndStartsNothing) {
  TempDir dir;
  const std::string link = (dir.path / "missing" / "ttyEMU").string();
  std::mutex mu;
  EmulatorPort port("Test emulator", link, &mu);
  bool opened = false, served = false;
  try {
    port.Start([&] { opened = true; }, [&] { served = true; });
    FAIL() << "Start() should have thrown";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Test emulator"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(port.running());
  EXPECT_FALSE(opened);
  EXPECT_FALSE(served);
  EXPECT_EQ(port.slave_path(), "");
}

}  // namespace
}  // namespace lookout::devices
