#include "tools/emulator_serve.h"

#include <chrono>
#include <iostream>
#include <thread>

#include "common/atomic_file.h"
#include "tools/interrupt.h"

namespace lookout::tools {

void AnnounceAndServe(const std::string& slave_path, const std::string& path_file, double duration_s) {
  std::cout << slave_path << std::endl;
  if (!path_file.empty()) WriteFileAtomically(path_file, slave_path + "\n");
  InstallInterruptHandler();
  const auto t0 = std::chrono::steady_clock::now();
  while (!Interrupted() && (duration_s == 0 || std::chrono::steady_clock::now() - t0 <
                                            std::chrono::duration<double>(duration_s)))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

}  // namespace lookout::tools
