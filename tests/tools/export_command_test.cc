// `lookout export`: a bundle of the model and the settings of a configuration, with the
// figures of scenario runs (the format itself is tests/tools/run/bundle_test.cc).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

TEST(ExportCommandTest, WritesTheConfigsSettingsAndTheFiguresOfItsRuns) {
  const auto dir = testing::ScratchDir("export");
  WriteFileAtomically(dir / "robot.yml", "pointing: {rule: predictive, th_u_px: 30}\nlaser: {resolution_m: 0.04}\n");
  WriteFileAtomically(dir / "eval.json", "{\"fppw\": 1e-4}\n");
  const auto r = testing::RunLookout("export --quiet --config '" + (dir / "robot.yml").string() + "' --output '" +
                                     (dir / "b.lkb").string() + "' --evaluate static,moving --duration 1 --figures '" +
                                     (dir / "eval.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto b = nlohmann::json::parse(ReadFile(dir / "b.lkb"));
  EXPECT_EQ(b["format"], "lookout-bundle");
  EXPECT_EQ(b["version"], 1);
  EXPECT_EQ(b["model"]["name"], "inria_scene15_weighted_h992");  // the shipped runtime model
  EXPECT_EQ(b["settings"]["pointing"]["rule"], "predictive");
  EXPECT_EQ(b["settings"]["pointing"]["th_u_px"], 30);
  EXPECT_EQ(b["settings"]["laser"]["resolution_m"], 0.04);
  EXPECT_EQ(b["settings"]["detector"]["first_scale"], 1.3);  // the defaults are written too
  ASSERT_EQ(b["evaluation"]["scenarios"].size(), 2u);
  const auto& run = b["evaluation"]["scenarios"][1];
  EXPECT_EQ(run["scenario"], "moving");
  EXPECT_EQ(run["cycles"], 40);  // 1 s at 40 Hz
  EXPECT_TRUE(run.contains("target_correct_fraction"));
  EXPECT_TRUE(run.contains("identified_fraction"));
  EXPECT_EQ(b["evaluation"]["documents"][(dir / "eval.json").string()]["fppw"], 1e-4);
}

TEST(ExportCommandTest, BadInputExitsNonZeroNamingIt) {
  const auto dir = testing::ScratchDir("bad");
  EXPECT_EQ(testing::RunLookout("export").exit_code, 2);  // --output is required
  const auto missing = testing::RunLookout("export --model '" + (dir / "none.lkm").string() + "' --output '" +
                                           (dir / "b.lkb").string() + "'");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("none.lkm"), std::string::npos) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "b.lkb"));
  EXPECT_EQ(testing::RunLookout("export --output '" + (dir / "b.lkb").string() + "' --evaluate sideways").exit_code, 2);
}

}  // namespace
}  // namespace lookout
