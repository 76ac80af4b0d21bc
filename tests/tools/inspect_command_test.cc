// `lookout inspect`: what a model or a bundle holds, as text and as JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

std::string ShippedModel() {
  return (std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "inria_scene15_weighted_h992.lkm").string();
}

// Every bundled setting, the model's HOG options, stages and provenance, and the figures.
TEST(InspectCommandTest, ShowsEveryOptionOfABundle) {
  const auto dir = testing::ScratchDir("inspect");
  const std::string bundle = (dir / "b.lkb").string();
  ASSERT_EQ(testing::RunLookout("export --quiet --output '" + bundle + "' --evaluate static --duration 1").exit_code, 0);
  const auto j = testing::RunLookout("inspect --json '" + bundle + "'");
  ASSERT_EQ(j.exit_code, 0) << j.output;
  const auto d = nlohmann::json::parse(j.output);
  EXPECT_EQ(d["type"], "bundle");
  EXPECT_EQ(d["model"]["kind"], "weighted");
  EXPECT_EQ(d["model"]["num_stages"], d["model"]["stages"].size());
  const auto text = testing::RunLookout("inspect '" + bundle + "'");
  ASSERT_EQ(text.exit_code, 0) << text.output;
  // The text shows each leaf of the JSON: every setting, HOG option, provenance field.
  size_t settings = 0;
  for (const auto& [section, keys] : d["settings"].items())
    for (const auto& [key, value] : keys.items()) {
      ++settings;
      const std::string v = value.is_string() ? value.get<std::string>() : value.dump();
      EXPECT_NE(text.output.find("  " + section + "." + key + " = " + v + "\n"), std::string::npos)
          << section << "." << key;
    }
  EXPECT_GE(settings, 40u);
  for (const auto& [key, value] : d["model"]["hog"].items())
    EXPECT_NE(text.output.find("  hog." + key + " = " + value.dump() + "\n"), std::string::npos) << key;
  for (const char* k : {"tool", "created", "data", "options", "notes"})
    EXPECT_NE(text.output.find("  provenance." + std::string(k) + " = "), std::string::npos) << k;
  EXPECT_NE(text.output.find("  scenarios[0].target_correct_fraction = "), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("13 stages"), std::string::npos);
}

TEST(InspectCommandTest, ShowsAModelFile) {
  const auto r = testing::RunLookout("inspect '" + ShippedModel() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(": model\nmodel: weighted cascade (model format 1), 13 stages"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  provenance.tool = lookout"), std::string::npos);
  const auto j = nlohmann::json::parse(testing::RunLookout("inspect --json '" + ShippedModel() + "'").output);
  EXPECT_EQ(j["type"], "model");
  EXPECT_EQ(j["model"]["stages"][0]["stage"], 1);
  EXPECT_TRUE(j["model"]["stages"][0].contains("beta"));
}

TEST(InspectCommandTest, AFileThatIsNeitherExitsOneNamingIt) {
  const auto dir = testing::ScratchDir("bad");
  WriteFileAtomically(dir / "x.lkb", "{\"format\": \"lookout-bundle\", \"version\": 9}");
  const auto r = testing::RunLookout("inspect '" + (dir / "x.lkb").string() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("x.lkb: field 'version' = 9"), std::string::npos) << r.output;
  EXPECT_EQ(testing::RunLookout("inspect").exit_code, 2);
}

}  // namespace
}  // namespace lookout
