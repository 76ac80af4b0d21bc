#include "tools/interrupt.h"

#include <signal.h>

#include <atomic>
#include <csignal>

namespace lookout::tools {
namespace {

// A lock-free atomic is async-signal-safe to store from a handler.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

void OnSignal(int sig) { g_signal.store(sig, std::memory_order_relaxed); }

}  // namespace

void InstallInterruptHandler() {
  static const bool installed = [] {
    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;  // a second signal: the default action (the program ends)
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return true;
  }();
  (void)installed;
}

bool Interrupted() { return g_signal.load(std::memory_order_relaxed) != 0; }

int InterruptSignal() { return g_signal.load(std::memory_order_relaxed); }

std::function<bool()> InterruptStop() {
  InstallInterruptHandler();
  return [] { return Interrupted(); };
}

}  // namespace lookout::tools
