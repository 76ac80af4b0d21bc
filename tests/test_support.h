// Helpers shared by the test programs: where the real data lives, a skip that names
// the missing data, scratch folders, and running the built `lookout` program.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <random>
#include <string>
#include <vector>

namespace lookout::testing {

// LOOKOUT_DATA, or ../shared/datasets beside the repository.
inline std::filesystem::path DataRoot() {
  if (const char* env = std::getenv("LOOKOUT_DATA"); env && *env) return env;
  return std::filesystem::path(LOOKOUT_SOURCE_DIR) / ".." / "shared" / "datasets";
}

// A fresh, empty folder for one test. The process id is part of the name, so that two
// runs of the same test (two build folders, ctest -j) never share one.
inline std::filesystem::path ScratchDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "lookout-tests" /
             (std::string(info->test_suite_name()) + "." + info->name() + "." + name + "." +
              std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // Removed when the test program exits (set LOOKOUT_KEEP_SCRATCH=1 to keep them).
  struct Cleaner {
    std::vector<std::filesystem::path> dirs;
    ~Cleaner() {
      if (std::getenv("LOOKOUT_KEEP_SCRATCH")) return;
      std::error_code ec;
      for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
    }
  };
  static Cleaner cleaner;
  cleaner.dirs.push_back(dir);
  return dir;
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs the built `lookout` program with the given argument string (shell syntax), with
// `env` (shell assignments, e.g. "LOOKOUT_SIMD=avx2") in its environment.
CommandResult RunLookout(const std::string& args, const std::string& env = "");

// Starts argv[0] (searched in PATH) with `args`, stdout and stderr to `log`; with
// `own_group`, in a process group of its own (so that its children end with it). -1 when
// it cannot start.
pid_t SpawnProcess(const std::vector<std::string>& args, const std::filesystem::path& log,
                   bool own_group = false);

// The built `lookout` program started in the background with `args` (one argument each,
// no shell), its stdout and stderr into `log`; the child's pid (-1: it could not start).
// End it with kill() and collect it with WaitForExit.
pid_t SpawnLookout(const std::vector<std::string>& args, const std::filesystem::path& log);
// Waits up to timeout_s for the child `pid` to end; its exit status (WEXITSTATUS), 128 +
// the signal when a signal killed it, or -1 when it was still running (it is then killed
// with SIGKILL and collected).
int WaitForExit(pid_t pid, double timeout_s);

// The subcommands `lookout --help` lists, in its order; the two-word ones ("bench hog")
// as two words, as they are typed.
std::vector<std::string> ListedCommands();

// A writer killed in the middle of a write: a child process starts
// WriteFileAtomically(path, ...), writes the first half of `bytes` (flushed, so they are
// in the temporary file), tells the parent, and is killed with SIGKILL while the write is
// still open. Returns true when the child was killed that way (false: it could not be
// set up, or the child died otherwise).
bool KillWhileWriting(const std::filesystem::path& path, const std::string& bytes);

// Reads every input the fuzzer `target` found (fuzz/regressions/TARGET/) with `read`; each
// must be read or rejected with std::runtime_error (the parser's "file:line: why"):
// anything else, or a sanitizer report, fails the test. Returns how many were read; a
// missing folder fails the test (and reads none).
inline int ReplayFuzzFindings(const std::string& target,
                              const std::function<void(const std::filesystem::path&)>& read) {
  const auto dir = std::filesystem::path(LOOKOUT_SOURCE_DIR) / "fuzz" / "regressions" / target;
  EXPECT_TRUE(std::filesystem::is_directory(dir)) << dir;
  if (!std::filesystem::is_directory(dir)) return 0;
  int replayed = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    try {
      read(e.path());
    } catch (const std::runtime_error&) {
    }
    ++replayed;
  }
  return replayed;
}

}  // namespace lookout::testing

// Skips the test, in one line naming the data that is missing.
#define LOOKOUT_REQUIRE_DATA(relpath)                                               \
  do {                                                                              \
    const auto _p = ::lookout::testing::DataRoot() / (relpath);                     \
    if (!std::filesystem::exists(_p))                                               \
      GTEST_SKIP() << "data missing: " << _p.string() << " (set LOOKOUT_DATA)";     \
  } while (0)

// Skips the test, in one line, when this CPU (or build) cannot run the SIMD target
// (a hog::SimdTarget; the including file includes hogcore/simd_target.h).
#define LOOKOUT_REQUIRE_SIMD(target)                                                        \
  do {                                                                                      \
    if (!::lookout::hog::SimdTargetSupported(target))                                       \
      GTEST_SKIP() << "SIMD target " << ::lookout::hog::SimdTargetName(target)              \
                   << " not supported here (CPU " << ::lookout::hog::CpuModelName() << ": " \
                   << ::lookout::hog::CpuSimdFeatures() << "): its kernels are built, not run"; \
  } while (0)

// The SIMD targets as a test parameter, named by SimdTargetName.
#define LOOKOUT_ALL_SIMD_TARGETS                                                           \
  ::testing::Values(::lookout::hog::SimdTarget::kBaseline, ::lookout::hog::SimdTarget::kAvx2, \
                    ::lookout::hog::SimdTarget::kAvx512),                                  \
      [](const auto& info) { return std::string(::lookout::hog::SimdTargetName(info.param)); }
