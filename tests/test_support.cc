#include "tests/test_support.h"

#include <array>
#include <cstdio>
#include <sys/wait.h>

namespace lookout::testing {

CommandResult RunLookout(const std::string& args) {
  CommandResult result;
  const std::string cmd = std::string("'") + LOOKOUT_BINARY + "' " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) result.output.append(buf.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace lookout::testing
