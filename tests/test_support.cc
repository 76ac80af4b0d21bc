#include "tests/test_support.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "common/atomic_file.h"

namespace lookout::testing {

CommandResult RunLookout(const std::string& args, const std::string& env) {
  CommandResult result;
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + "'" + LOOKOUT_BINARY + "' " +
                          args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) result.output.append(buf.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

bool KillWhileWriting(const std::filesystem::path& path, const std::string& bytes) {
  int ready[2];
  if (pipe(ready) != 0) return false;
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    // Child: only async-signal-safe exits from here on (no gtest, no destructors).
    close(ready[0]);
    try {
      WriteFileAtomically(path, [&](std::ostream& out) {
        out.write(bytes.data(), std::streamsize(bytes.size() / 2));
        out.flush();
        const char c = 'w';
        if (write(ready[1], &c, 1) != 1) _exit(3);
        for (;;) pause();  // killed here, halfway through the file
      });
    } catch (...) {
    }
    _exit(4);
  }
  close(ready[1]);
  char c = 0;
  const bool started = read(ready[0], &c, 1) == 1;
  close(ready[0]);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  return started && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

std::vector<std::string> ListedCommands() {
  const auto r = RunLookout("--help");
  std::vector<std::string> names;
  std::istringstream in(r.output);
  std::string line;
  bool in_list = false;
  while (std::getline(in, line)) {
    if (line == "commands:") {
      in_list = true;
      continue;
    }
    if (!in_list || line.size() < 3 || line[0] != ' ') continue;
    std::istringstream words(line);
    std::string first, second;
    words >> first;
    if (first == "bench") {
      words >> second;
      first += " " + second;
    }
    names.push_back(first);
  }
  return names;
}

}  // namespace lookout::testing
