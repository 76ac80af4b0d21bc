#include "tests/test_support.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <thread>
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

pid_t SpawnProcess(const std::vector<std::string>& args, const std::filesystem::path& log, bool own_group) {
  std::vector<std::string> argv_s = args;
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  if (own_group) {
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);
  }
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  return rc == 0 ? pid : -1;
}

pid_t SpawnLookout(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> argv = {LOOKOUT_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return SpawnProcess(argv, log);
}

int WaitForExit(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0) return -1;
    if (std::chrono::steady_clock::now() > end) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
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
