// `lookout train` and `lookout convert` as a user runs them: a training run really killed
// after its first checkpoint and resumed gives the same model as an uninterrupted run.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <random>
#include <fstream>
#include <sstream>
#include <thread>

#include "cascade/model_file.h"
#include "common/atomic_file.h"
#include "tests/test_support.h"
#include "tests/train/synthetic_data.h"
#include "train/checkpoint.h"

extern char** environ;

namespace lookout::train {
namespace {

std::string TrainArgs(const testing::SyntheticSet& set, int stages = 4, int min_positives = 20) {
  return "train --pos-list " + set.pos_list.string() + " --neg-list " + set.neg_list.string() +
         " --stages " + std::to_string(stages) + " --min-positives " +
         std::to_string(min_positives) + " --max-weak 8 --negatives 100 --neg-scale-max 1.5 --quiet";
}

// Spawns `lookout <args>` with its output to /dev/null; returns the child's pid (0 on failure).
pid_t SpawnLookout(const std::string& args) {
  std::vector<std::string> argv = {LOOKOUT_BINARY};
  std::istringstream in(args);
  for (std::string w; in >> w;) argv.push_back(w);
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, cargv[0], &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : 0;
}

TEST(TrainCommandTest, KillAndResumeGivesTheIdenticalModel) {
  const auto dir = lookout::testing::ScratchDir("k");
  const auto set = testing::WriteSyntheticSet(dir / "data", 60, 16, 11);
  const std::string args = TrainArgs(set);

  const auto whole = lookout::testing::RunLookout(args + " --out " + (dir / "whole").string());
  ASSERT_EQ(whole.exit_code, 0) << whole.output;

  // The interrupted run pauses 3 s after each checkpoint so the kill lands between stages
  // 1 and 4; it is killed with SIGKILL (no chance to clean up) once the checkpoint counts a stage.
  const auto out = dir / "killed";
  const pid_t pid = SpawnLookout(args + " --checkpoint-pause-ms 3000 --out " + out.string());
  ASSERT_GT(pid, 0);
  // The run writes a checkpoint of zero stages at its start; wait for the first stage's.
  auto stages_done = [&] {
    try {
      return Checkpoint::Load(out).stages_done;
    } catch (const std::exception&) {
      return -1;  // not written yet
    }
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (stages_done() < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GE(stages_done(), 1);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const Checkpoint at_kill = Checkpoint::Load(out);
  ASSERT_FALSE(at_kill.finished);
  ASSERT_GE(at_kill.stages_done, 1);
  ASSERT_LT(at_kill.stages_done, 4);

  // Without --resume the folder is refused; with it, training continues.
  const auto refused = lookout::testing::RunLookout(args + " --out " + out.string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("--resume"), std::string::npos) << refused.output;
  const auto resumed = lookout::testing::RunLookout(args + " --resume " + out.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed after"), std::string::npos) << resumed.output;

  const auto a = cascade::LoadModel(dir / "whole" / "cascade.lkm").classical;
  const auto b = cascade::LoadModel(out / "cascade.lkm").classical;
  ASSERT_GE(a.num_stages(), 2u);
  EXPECT_TRUE(a.SameClassifier(b));
  EXPECT_EQ(Checkpoint::Load(out).stats.size(), a.num_stages());

  // Resuming with other options is refused, naming the option.
  const auto other = lookout::testing::RunLookout(args + " --max-false-alarm 0.4 --resume " + out.string());
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.output.find("options differ"), std::string::npos) << other.output;
}

// SIGKILL at 20 random moments of a small real training run (stage boundaries, the middle
// of mining or boosting, model and checkpoint writes, start-up), each followed by a resume
// to the end: every resumed model is the uninterrupted run's file, byte for byte
// (SOURCE_DATE_EPOCH fixes the one time stamp in it).
TEST(TrainCommandTest, KilledAtTwentyRandomPointsAndResumedGivesTheSameModelFile) {
  const auto dir = lookout::testing::ScratchDir("k20");
  const auto set = testing::WriteSyntheticSet(dir / "data", 60, 16, 13);
  const std::string args = TrainArgs(set, 5) + " --threads 1";
  ASSERT_EQ(setenv("SOURCE_DATE_EPOCH", "1700000000", 1), 0);
  struct Unset {
    ~Unset() { unsetenv("SOURCE_DATE_EPOCH"); }
  } unset;

  // Every run uses the same folder: the model's notes name it.
  const auto out = dir / "run";
  const auto t0 = std::chrono::steady_clock::now();
  const auto whole = lookout::testing::RunLookout(args + " --out " + out.string());
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const std::string expected = ReadFile(out / "cascade.lkm");
  ASSERT_GE(cascade::LoadModel(out / "cascade.lkm").classical.num_stages(), 3u);

  std::mt19937 rng(20);
  std::uniform_real_distribution<double> when(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    // A kill must land while the run works: a run that ended first (machines and loads
    // differ from the timed run) is tried again with the kill earlier.
    double at_s = when(rng) * run_s;
    bool killed = false;
    for (int attempt = 0; attempt < 6 && !killed; ++attempt) {
      if (attempt > 0) at_s /= 2;
      std::filesystem::remove_all(out);
      const pid_t pid = SpawnLookout(args + " --out " + out.string());
      ASSERT_GT(pid, 0);
      std::this_thread::sleep_for(std::chrono::duration<double>(at_s));
      kill(pid, SIGKILL);
      int status = 0;
      waitpid(pid, &status, 0);
      killed = WIFSIGNALED(status);
    }
    ASSERT_TRUE(killed) << "kill " << i << ": every run ended before its kill";
    // What a user does next: resume the folder if it holds a run, else start it again.
    const bool has_run = std::filesystem::exists(Checkpoint::PathIn(out));
    const auto next = lookout::testing::RunLookout(args + (has_run ? " --resume " : " --out ") +
                                                   out.string());
    ASSERT_EQ(next.exit_code, 0) << "kill " << i << " at " << at_s << " s: " << next.output;
    EXPECT_EQ(ReadFile(out / "cascade.lkm"), expected) << "kill " << i << " at " << at_s << " s";
  }
}

TEST(TrainCommandTest, ListsUnreadableImagesAndRefusesTooFewPositives) {
  const auto dir = lookout::testing::ScratchDir("d");
  const auto set = testing::WriteSyntheticSet(dir / "data", 30, 4, 12);
  std::ofstream(dir / "data" / "pos" / "broken.png") << "not a png";
  std::ofstream(set.pos_list, std::ios::app) << "pos/broken.png\npos/missing.png\n";
  const auto r = lookout::testing::RunLookout(TrainArgs(set, 4, 40) + " --out " +
                                              (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("too few positives: 30"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("broken.png: not a decodable image"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing.png: cannot be read"), std::string::npos) << r.output;
  // With enough positives the same data trains, and the skipped files are listed.
  const auto ok = lookout::testing::RunLookout(TrainArgs(set, 1) + " --out " + (dir / "ok").string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("skipped " + (dir / "data" / "pos" / "broken.png").string()), std::string::npos)
      << ok.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "ok" / "stages.csv"));
}

TEST(TrainCommandTest, UsageErrorsExitWithTwo) {
  EXPECT_EQ(lookout::testing::RunLookout("train --pos-list a --neg-list b").exit_code, 2);  // no --out
  EXPECT_EQ(lookout::testing::RunLookout("train --pos-list a --neg-list b --out x --stages 0").exit_code, 2);
  EXPECT_EQ(lookout::testing::RunLookout("train --bogus").exit_code, 2);
  EXPECT_EQ(lookout::testing::RunLookout("convert --model x.lkm").exit_code, 2);
}

TEST(ConvertCommandTest, WritesACalibratedWeightedCascade) {
  const auto dir = lookout::testing::ScratchDir("c");
  const auto set = testing::WriteSyntheticSet(dir / "data", 60, 16, 13);
  ASSERT_EQ(lookout::testing::RunLookout(TrainArgs(set) + " --out " + (dir / "t").string()).exit_code, 0);
  const auto r = lookout::testing::RunLookout(
      "convert --model " + (dir / "t" / "cascade.lkm").string() + " --output " +
      (dir / "w.lkm").string() + " --pos-list " + set.pos_list.string() + " --neg-list " +
      set.neg_list.string() + " --target-hit-rate 0.95");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("target 0.95000"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("accepted (FPPW)"), std::string::npos) << r.output;
  const auto m = cascade::LoadModel(dir / "w.lkm");
  ASSERT_TRUE(m.weighted.has_value());
  EXPECT_NE(m.weighted->provenance().notes.find("target hit rate 0.95"), std::string::npos);
  // --operating-neg-list: the floor goes into the file and its provenance, and the flag's
  // root without its list is a usage error.
  const auto op = lookout::testing::RunLookout(
      "convert --model " + (dir / "t" / "cascade.lkm").string() + " --output " +
      (dir / "op.lkm").string() + " --pos-list " + set.pos_list.string() +
      " --operating-neg-list " + set.neg_list.string());
  ASSERT_EQ(op.exit_code, 0) << op.output;
  EXPECT_NE(op.output.find("operating point: signed score >= "), std::string::npos) << op.output;
  const auto mo = cascade::LoadModel(dir / "op.lkm");
  ASSERT_TRUE(mo.weighted && mo.weighted->operating_min_score());
  EXPECT_GE(*mo.weighted->operating_min_score(), float(mo.weighted->num_stages()) - 0.5f);
  EXPECT_NE(mo.weighted->provenance().notes.find("operating point"), std::string::npos);
  EXPECT_EQ(lookout::testing::RunLookout("convert --model " + (dir / "t" / "cascade.lkm").string() +
                                         " --output " + (dir / "x.lkm").string() + " --pos-list " +
                                         set.pos_list.string() + " --operating-neg-root /tmp")
                .exit_code,
            2);
  // Converting a file that is not a model fails naming the file.
  const auto bad = lookout::testing::RunLookout("convert --model " + set.pos_list.string() +
                                                " --output " + (dir / "x.lkm").string() +
                                                " --pos-list " + set.pos_list.string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("not a lookout model"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace lookout::train
