#include "tools/emulator_serve.h"

#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

#include "common/atomic_file.h"

namespace lookout::tools {
namespace {
volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }
}  // namespace

void AnnounceAndServe(const std::string& slave_path, const std::string& path_file, double duration_s) {
  std::cout << slave_path << std::endl;
  if (!path_file.empty()) WriteFileAtomically(path_file, slave_path + "\n");
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const auto t0 = std::chrono::steady_clock::now();
  while (!g_stop && (duration_s == 0 || std::chrono::steady_clock::now() - t0 <
                                            std::chrono::duration<double>(duration_s)))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

}  // namespace lookout::tools
