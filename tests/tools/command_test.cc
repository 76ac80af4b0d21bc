// The command line's one dialect (tools/command.h), checked on the built program: the
// help of every subcommand is walked and each option is held to the rules; the old
// spellings of the contract flags still work for one release, with a deprecation line.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "tests/test_support.h"

namespace lookout {
namespace {

struct HelpOption {
  std::string name;         // without the dashes
  bool takes_value = false;
  std::string help;         // the description, continuation lines joined
};

// The options Boost prints for `lookout <command> --help`.
std::vector<HelpOption> Options(const std::string& command) {
  const auto r = testing::RunLookout(command + " --help");
  EXPECT_EQ(r.exit_code, 0) << command << ": " << r.output;
  std::vector<HelpOption> options;
  std::istringstream in(r.output);
  std::string line;
  const std::regex head(R"(^  (?:-[a-z] \[ )?--([a-z0-9-]+)(?: \])?( arg)?(?: \(=[^)]*\))?\s*(.*)$)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (line.rfind("old spellings", 0) == 0) break;  // the deprecated list, not options
    if (std::regex_match(line, m, head)) {
      options.push_back({m[1], m[2].matched, m[3]});
    } else if (!options.empty() && line.rfind("      ", 0) == 0) {
      const auto text = line.substr(line.find_first_not_of(' '));
      options.back().help += (options.back().help.empty() ? "" : " ") + text;
    }
  }
  for (auto& o : options) {  // Boost's wrapping leaves trailing spaces
    o.help = std::regex_replace(o.help, std::regex(" +"), " ");
    while (!o.help.empty() && o.help.back() == ' ') o.help.pop_back();
  }
  return options;
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A name that says the option is an angle, a length, a time or a rate.
bool IsQuantity(const std::string& name) {
  static const std::vector<std::string> kWords = {
      "mount", "resolution", "radius", "gate", "distance", "range", "width", "height", "size",
      "clearing", "stride", "offset", "origin", "roi", "margin", "depth", "separation", "growth",
      "duration", "timeout", "interval", "coast", "span", "anticipation", "memory", "pause",
      "silence", "speed", "acceleration", "rate", "fov", "angle", "theta", "step"};
  // Ratios and counts that share a word with a quantity.
  static const std::set<std::string> kDimensionless = {
      "scale-step", "neg-scale-step", "depth-ratio", "min-hit-rate", "target-hit-rate",
      "static-min-occupied", "tree-depth", "coast-fresh-fraction"};
  if (kDimensionless.count(name)) return false;
  for (const auto& w : kWords)
    if (Contains(name, w)) return true;
  return false;
}

TEST(CommandTest, EveryQuantityOptionStatesItsUnit) {
  const std::regex unit(R"(\[([a-z/^0-9, ]+)\])");
  static const std::set<std::string> kUnits = {
      "m", "s", "ms", "hz", "deg", "m/s", "px", "steps", "steps/s", "steps/s^2", "cells",
      "scans", "m/px", "arcsec", "frames", "files", "windows", "m/m", "deg/deg", "beams",
      "m, m, deg"};
  int checked = 0;
  for (const auto& c : testing::ListedCommands()) {
    for (const auto& o : Options(c)) {
      if (!o.takes_value || !IsQuantity(o.name)) continue;
      ++checked;
      std::smatch m;
      std::string lower = o.help;
      std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
      ASSERT_TRUE(std::regex_search(lower, m, unit))
          << "lookout " << c << " --" << o.name << ": no [unit] in '" << o.help << "'";
      EXPECT_TRUE(kUnits.count(m[1])) << "lookout " << c << " --" << o.name << ": unknown unit " << m[0];
      // Angles are degrees on the command line.
      EXPECT_FALSE(Contains(lower, "radian") || Contains(lower, "[rad]"))
          << "lookout " << c << " --" << o.name << ": " << o.help;
    }
  }
  EXPECT_GT(checked, 45);  // track, run, sim, ptu-emulator, bench grid, detect, ... all seen
}

TEST(CommandTest, BooleansAreSwitchPairs) {
  for (const auto& c : testing::ListedCommands()) {
    const auto options = Options(c);
    std::set<std::string> names;
    for (const auto& o : options) names.insert(o.name);
    for (const auto& o : options) {
      if (o.takes_value || o.name == "help") continue;
      if (o.name.rfind("no-", 0) == 0) {
        EXPECT_TRUE(names.count(o.name.substr(3))) << "lookout " << c << " --" << o.name << " has no --" << o.name.substr(3);
      } else {
        EXPECT_TRUE(names.count("no-" + o.name)) << "lookout " << c << " --" << o.name << " has no --no-" << o.name;
      }
    }
  }
}

TEST(CommandTest, OutIsAFolderOutputAFileJsonADocumentJsonlLines) {
  int outs = 0, outputs = 0, jsons = 0, jsonls = 0;
  for (const auto& c : testing::ListedCommands()) {
    for (const auto& o : Options(c)) {
      if (o.name == "out") {
        ++outs;
        EXPECT_TRUE(o.help.rfind("DIR:", 0) == 0) << "lookout " << c << " --out: " << o.help;
      } else if (o.name == "output") {
        ++outputs;
        EXPECT_TRUE(o.help.rfind("FILE:", 0) == 0) << "lookout " << c << " --output: " << o.help;
      } else if (o.name == "json") {
        ++jsons;
        EXPECT_TRUE(Contains(o.help, "JSON document")) << "lookout " << c << " --json: " << o.help;
        EXPECT_FALSE(Contains(o.help, "lines")) << "lookout " << c << " --json: " << o.help;
      } else if (o.name == "jsonl") {
        ++jsonls;
        EXPECT_TRUE(Contains(o.help, "JSON lines")) << "lookout " << c << " --jsonl: " << o.help;
      } else if (o.name == "threads") {
        EXPECT_TRUE(Contains(o.help, "0: all cores")) << "lookout " << c << " --threads: " << o.help;
      }
    }
  }
  EXPECT_GE(outs, 4);     // demo, detect, sim, train
  EXPECT_GE(outputs, 3);  // hog, convert, train-svm
  EXPECT_GE(jsons, 2);    // eval, track
  EXPECT_GE(jsonls, 3);   // detect, run, track
}

TEST(CommandTest, ThreadsDefaultToAllCores) {
  for (const std::string c : {"detect", "eval", "train", "train-svm"}) {
    const auto r = testing::RunLookout(std::string(c) + " --help");
    EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(--threads arg \(=0\))"))) << c << ": " << r.output;
  }
}

TEST(CommandTest, SwitchValueFormsAndBothSpellingsAreHandled) {
  // Both forms of one switch: a usage error naming them.
  auto r = testing::RunLookout("sim --scenario static --out x --plain --no-plain");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Contains(r.output, "--plain, --no-plain")) << r.output;
  // A word that is not a boolean after --switch=.
  r = testing::RunLookout("sim --scenario static --out x --plain=maybe");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST(CommandTest, OldSpellingsStillWorkWithADeprecationLine) {
  const auto dir = testing::ScratchDir("old");
  // sim writes a short log for track.
  ASSERT_EQ(testing::RunLookout("sim --scenario moving --duration 2 --plain --out '" + dir.string() + "'").exit_code, 0);
  const std::string log = (dir / "moving.robotlaser1.log").string();
  // track --mount (radians) reads as --mount-deg (degrees); --predict 1 / --gate-counts 0 as
  // the switches; --objects as --jsonl.
  const auto old_run = testing::RunLookout(
      "track --log '" + log + "' --mount 0.1,0,1.5707963267948966 --predict 1 --gate-counts 0 --objects '" +
      (dir / "old.jsonl").string() + "' --json '" + (dir / "old.json").string() + "'");
  ASSERT_EQ(old_run.exit_code, 0) << old_run.output;
  EXPECT_TRUE(Contains(old_run.output, "--mount (x,y,theta with theta in radians) is deprecated")) << old_run.output;
  EXPECT_TRUE(Contains(old_run.output, "use --mount-deg")) << old_run.output;
  EXPECT_TRUE(Contains(old_run.output, "--predict 1 is deprecated")) << old_run.output;
  EXPECT_TRUE(Contains(old_run.output, "use --no-gate-counts")) << old_run.output;
  const auto new_run = testing::RunLookout(
      "track --log '" + log + "' --mount-deg 0.1,0,90 --predict --no-gate-counts --jsonl '" +
      (dir / "new.jsonl").string() + "' --json '" + (dir / "new.json").string() + "'");
  ASSERT_EQ(new_run.exit_code, 0) << new_run.output;
  EXPECT_FALSE(Contains(new_run.output, "deprecated")) << new_run.output;
  std::ifstream a(dir / "old.jsonl"), b(dir / "new.jsonl");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  ASSERT_FALSE(sa.str().empty());
  EXPECT_EQ(sa.str(), sb.str());  // same objects: the mount and switches read alike
  // hog --out FILE reads as --output FILE.
  {
    const auto r = testing::RunLookout("hog --image /nonexistent.png --out '" + (dir / "f.npy").string() + "'");
    EXPECT_TRUE(Contains(r.output, "--out (a file) is deprecated")) << r.output;
    EXPECT_TRUE(Contains(r.output, "use --output")) << r.output;
    EXPECT_EQ(r.exit_code, 1) << r.output;  // the image is missing: not a usage error
  }
  // run --json (lines) reads as --jsonl, --leave-for-next false as --no-leave-for-next.
  {
    const auto r = testing::RunLookout("run --scenario static --duration 1 --quiet --leave-for-next false --json '" +
                                       (dir / "c.jsonl").string() + "' --summary '" + (dir / "s.json").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(Contains(r.output, "use --jsonl")) << r.output;
    EXPECT_TRUE(Contains(r.output, "use --no-leave-for-next")) << r.output;
    EXPECT_TRUE(std::filesystem::file_size(dir / "c.jsonl") > 0);
  }
  // convert and train-svm --out FILE read as --output FILE: the missing inputs fail (1),
  // not the spelling (2).
  for (const std::string c : {"convert --model /nonexistent.lkm --pos-list /nonexistent.lst",
                              "train-svm --pos-list /nonexistent.lst --pos-root / --neg-list /nonexistent.lst --neg-root /"}) {
    const auto r = testing::RunLookout(c + " --out '" + (dir / "x").string() + "'");
    EXPECT_EQ(r.exit_code, 1) << c << ": " << r.output;
    EXPECT_TRUE(Contains(r.output, "use --output")) << c << ": " << r.output;
  }
  // detect --json FILE (JSON lines) reads as --jsonl FILE.
  {
    const auto r = testing::RunLookout("detect --input /nonexistent.png --json '" + (dir / "d.jsonl").string() + "'");
    EXPECT_TRUE(Contains(r.output, "use --jsonl")) << r.output;
    EXPECT_NE(r.exit_code, 2) << r.output;
  }
  // Switches that were --no-x only keep that spelling: --no-gamma, --no-mirror-negatives, --no-roi.
  EXPECT_TRUE(Contains(testing::RunLookout("hog --help").output, "--no-gamma"));
  EXPECT_TRUE(Contains(testing::RunLookout("train --help").output, "--no-mirror-negatives"));
  EXPECT_TRUE(Contains(testing::RunLookout("run --help").output, "--no-roi"));
  // The help lists the old spellings.
  EXPECT_TRUE(Contains(testing::RunLookout("track --help").output, "--mount -> --mount-deg"));
}

TEST(CommandTest, BenchWithoutATargetIsAUsageError) {
  for (const std::string args : {"bench", "bench --anything", "bench nothing", "bench -x"})
    EXPECT_EQ(testing::RunLookout(args).exit_code, 2) << args;
  EXPECT_EQ(testing::RunLookout("bench --help").exit_code, 0);
  EXPECT_EQ(testing::RunLookout("bench grid --anything").exit_code, 2);
}

TEST(CommandTest, VersionIsTheProjectVersion) {
  // CMakeLists.txt's project(lookout VERSION ...) is the one place it is written.
  std::ifstream cmake(std::string(LOOKOUT_SOURCE_DIR) + "/CMakeLists.txt");
  std::stringstream text;
  text << cmake.rdbuf();
  std::smatch m;
  const std::string s = text.str();
  ASSERT_TRUE(std::regex_search(s, m, std::regex(R"(project\(lookout VERSION ([0-9.]+))")));
  const std::string version = m[1];
  EXPECT_TRUE(Contains(testing::RunLookout("version").output, "lookout " + version + "\n"));
  EXPECT_EQ(testing::RunLookout("--version").output, "lookout " + version + "\n");
}

}  // namespace
}  // namespace lookout
