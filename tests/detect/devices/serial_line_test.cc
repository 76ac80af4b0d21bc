#include "detect/devices/serial_line.h"

#include <gtest/gtest.h>

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "detect/devices/pseudo_terminal.h"

namespace lookout::devices {
namespace {

using namespace std::chrono_literals;

// A steady clock that records what the line tells it (device_clock.h's hooks).
class RecordingClock : public DeviceClock {
 public:
  Clock::time_point Now() const override { return Clock::now(); }
  Clock::duration RealFor(Clock::duration d) const override { return std::min<Clock::duration>(d, 1ms); }
  void Waiting(bool waiting) const override { Log(waiting ? "wait" : "done"); }
  void Received(size_t bytes) const override {
    std::lock_guard lock(mu_);
    received_ += bytes;
  }
  void Sent(size_t bytes) const override {
    std::lock_guard lock(mu_);
    sent_ += bytes;
  }
  void Discarded() const override { Log("discard"); }
  size_t sent() const {
    std::lock_guard lock(mu_);
    return sent_;
  }
  std::vector<std::string> events() const {
    std::lock_guard lock(mu_);
    return events_;
  }
  size_t received() const {
    std::lock_guard lock(mu_);
    return received_;
  }

 private:
  void Log(const char* e) const {
    std::lock_guard lock(mu_);
    events_.emplace_back(e);
  }
  mutable std::mutex mu_;
  mutable std::vector<std::string> events_;
  mutable size_t received_ = 0;
  mutable size_t sent_ = 0;
};

struct Terminal {
  PseudoTerminal pty = OpenPseudoTerminal("serial line test", "");
  ~Terminal() { ClosePseudoTerminal(&pty, ""); }
  void Send(const std::string& s) const { ASSERT_EQ(write(pty.master_fd, s.data(), s.size()), static_cast<ssize_t>(s.size())); }
};

// Waits (real time) until the line's OS buffer holds `n` bytes: the pseudo-terminal hands
// written bytes over in a kernel worker.
void AwaitPending(SerialLine& line, int n) {
  for (int i = 0; i < 2000; ++i) {
    int pending = 0;
    ioctl(line.native_handle(), FIONREAD, &pending);
    if (pending >= n) return;
    std::this_thread::sleep_for(1ms);
  }
  FAIL() << "the terminal never delivered " << n << " bytes";
}

// A line on a fresh terminal, opened with a recording clock.
class SerialLineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    line.set_clock(clock);
    line.Open(t.pty.slave_path, 115200);
  }
  Terminal t;
  std::shared_ptr<RecordingClock> clock = std::make_shared<RecordingClock>();
  SerialLine line;
};

TEST_F(SerialLineTest, TellsItsClockEachWaitAndEveryByteItTook) {
  EXPECT_EQ(clock->events(), (std::vector<std::string>{"discard"}));  // opening drops what was pending

  // Two pieces, the delimiter in the second: the wait takes both (and reports them as
  // they come, so a simulated clock can stop holding time for them).
  std::thread sender([&] {
    t.Send("abc");
    std::this_thread::sleep_for(20ms);
    t.Send("de\nfg");
  });
  std::string error;
  ASSERT_EQ(line.ReadUntil("\n", SerialLine::Clock::now() + 2s, &error), SerialLine::Wait::kReady) << error;
  sender.join();
  // What the wait took: at least up to the delimiter; any of "fg" it took is counted too.
  const size_t took = line.buffer().size();
  EXPECT_GE(took, 6u);
  EXPECT_EQ(clock->received(), took);
  EXPECT_EQ(clock->events(), (std::vector<std::string>{"discard", "wait", "done"}));

  // ReadAvailable takes what the OS holds, never waits, and counts it.
  t.Send("0123456789");
  AwaitPending(line, static_cast<int>(8 - took + 10));  // "fg" not yet taken, then ten
  const size_t before = clock->received();
  const size_t got = line.ReadAvailable();
  EXPECT_EQ(got, 8 - took + 10);
  EXPECT_EQ(clock->received(), before + got);
  EXPECT_EQ(line.ReadAvailable(), 0u);
  EXPECT_EQ(clock->received(), 18u);

  // A wait that times out is still one wait; DiscardInput tells the clock.
  line.buffer().consume(line.buffer().size());
  ASSERT_EQ(line.ReadUntil("\n", SerialLine::Clock::now() + 30ms, &error), SerialLine::Wait::kTimeout);
  line.DiscardInput();
  EXPECT_EQ(clock->events(), (std::vector<std::string>{"discard", "wait", "done", "wait", "done", "discard"}));
  EXPECT_EQ(line.buffer().size(), 0u);
}

TEST_F(SerialLineTest, CountsWhatItWritesAndDropsTheCountWhenTheDeviceIsGone) {
  std::string error;
  ASSERT_TRUE(line.Write("MD0000\n", &error)) << error;
  EXPECT_EQ(clock->sent(), 7u);  // counted (before the write: the device may read it first)
  char buf[16];
  ssize_t n = 0;
  for (int i = 0; i < 2000 && n <= 0; ++i, std::this_thread::sleep_for(1ms)) n = read(t.pty.master_fd, buf, sizeof buf);
  EXPECT_EQ(std::string(buf, static_cast<size_t>(std::max<ssize_t>(n, 0))), "MD0000\n");

  // Unplugged: the write fails, and what was counted on its way will never arrive.
  ClosePseudoTerminal(&t.pty, "");
  EXPECT_FALSE(line.Write("QT\n", &error));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(clock->events(), (std::vector<std::string>{"discard", "discard"}));
}

TEST_F(SerialLineTest, AnOverdueWaitNeitherWaitsNorTellsTheClock) {
  std::string error;
  EXPECT_EQ(line.ReadUntil("\n", SerialLine::Clock::now() - 1ms, &error), SerialLine::Wait::kTimeout);
  EXPECT_EQ(clock->events(), (std::vector<std::string>{"discard"}));
}

}  // namespace
}  // namespace lookout::devices
