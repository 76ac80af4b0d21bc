#include "tools/run/bundle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout::run {
namespace {

std::filesystem::path RuntimeModel() {
  return std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / kRuntimeModelFile;
}

// Settings that differ from the defaults in every section.
RobotConfig Evaluated() {
  return ParseRobotConfig(
      "laser: {resolution_m: 0.05, neighbour_radius: 2, track_gate_m: 0.4, source: log, log: site.log}\n"
      "camera: {width: 640, height: 480, fov_deg: 55.5, source: none}\n"
      "detector: {scale_step: 1.2, first_scale: 1.1, max_candidates: 300, nms_iou: 0.4, box: window}\n"
      "ptu: {resolution_arcsec: 92.5714, speed_steps: 1500, query_limits: false, pan_min_steps: -2000,\n"
      "      pan_max_steps: 2500, pan_direction: -1, device: /dev/ttyUSB0}\n"
      "pointing: {rule: predictive, column_model: pinhole, th_u_px: 25, mount: [0.1, 0, 5],\n"
      "           walker_memory_s: 0, anticipation_s: 0.5}\n",
      "evaluated.yml");
}

std::string ErrorOf(const std::string& bytes) {
  try {
    ParseBundle(bytes, "b.lkb");
  } catch (const BundleError& e) {
    return e.what();
  }
  return "";
}

// Replaces the first occurrence of `from` (which must be there) with `to`.
std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(BundleTest, RoundTripsTheModelAndEverySetting) {
  nlohmann::ordered_json figures = {{"scenarios", {{{"scenario", "static"}, {"identified_fraction", 0.75}}}}};
  const Bundle b = MakeBundle(RuntimeModel(), Evaluated(), figures);
  EXPECT_EQ(b.model_name, "inria_scene15_weighted_h992");
  EXPECT_EQ(b.model_bytes, ReadFile(RuntimeModel()));  // the evaluated file, verbatim
  const auto dir = testing::ScratchDir("bundle");
  SaveBundle(dir / "b.lkb", b);
  const Bundle r = LoadBundle(dir / "b.lkb");
  EXPECT_EQ(r.model_bytes, b.model_bytes);
  ASSERT_TRUE(r.model.weighted.has_value());
  EXPECT_TRUE(r.model.weighted->SameClassifier(*b.model.weighted));
  EXPECT_EQ(r.tool, b.tool);
  EXPECT_EQ(r.created, b.created);
  EXPECT_EQ(r.evaluation, figures);
  EXPECT_EQ(BundledSettingsJson(r.settings), BundledSettingsJson(Evaluated()));
  EXPECT_EQ(SerializeBundle(r), SerializeBundle(b));  // byte for byte
  // The values themselves, in the structs' units.
  EXPECT_EQ(r.settings.grid.grid.resolution_m, 0.05);
  EXPECT_EQ(r.settings.camera.width, 640);
  EXPECT_EQ(r.settings.camera.fov_rad, Evaluated().camera.fov_rad);
  EXPECT_EQ(r.settings.detector.scale_step, 1.2);
  EXPECT_EQ(r.settings.detector.box, vision::BoxConvention::kWindow);
  EXPECT_EQ(r.settings.ptu.pan_min_steps, -2000);
  EXPECT_EQ(r.settings.ptu.pan_direction, -1);
  EXPECT_FALSE(r.settings.ptu.query_limits);
  EXPECT_EQ(r.settings.runtime.planner.rule, pointing::PointingRule::kPredictive);
  EXPECT_EQ(r.settings.runtime.camera.mount.theta, Evaluated().runtime.camera.mount.theta);
  EXPECT_FALSE(r.settings.runtime.walker_memory);
  // The site's keys are not the model's: they stay out of the bundle.
  EXPECT_EQ(r.settings.laser_source, "simulator");
  EXPECT_EQ(r.settings.ptu.device, "emulator");
}

// What the issue names is bundled: grid, camera FOV and width, detector, PTU limits and
// resolution, pointing and fusion; sources, devices and outputs are not.
TEST(BundleTest, BundlesTheSettingsAModelIsEvaluatedWith) {
  std::set<std::string> bundled, site;
  for (const auto& k : RobotConfigKeys()) (k.bundled ? bundled : site).insert(k.section + "." + k.key);
  for (const char* k : {"laser.resolution_m", "laser.neighbour_radius", "laser.track_gate_m", "camera.width",
                        "camera.fov_deg", "detector.scale_step", "detector.stride", "detector.nms_iou",
                        "ptu.resolution_arcsec", "ptu.pan_min_steps", "ptu.pan_max_steps", "ptu.query_limits",
                        "pointing.rule", "pointing.th_u_px", "pointing.roi_detection", "pointing.mount"})
    EXPECT_TRUE(bundled.count(k)) << k;
  for (const char* k : {"laser.source", "laser.log", "laser.device", "camera.source", "camera.video",
                        "detector.model", "detector.bundle", "detector.peer", "ptu.device", "output.jsonl"})
    EXPECT_TRUE(site.count(k)) << k;
  size_t written = 0;
  const auto settings = BundledSettingsJson(RobotConfig{});
  for (const auto& [section, keys] : settings.items()) written += keys.size();
  EXPECT_EQ(written, bundled.size());
}

TEST(BundleTest, ApplySetsTheBundledKeysAndKeepsTheSite) {
  const Bundle b = MakeBundle(RuntimeModel(), Evaluated());
  RobotConfig site = ParseRobotConfig("laser: {source: log, log: run.log}\ncamera: {source: none}\nptu: {device: /dev/ttyUSB1}\n"
                                      "output: {summary: s.json}\n", "site.yml");
  const auto changed = ApplyBundle(b, &site);
  EXPECT_EQ(BundledSettingsJson(site), BundledSettingsJson(Evaluated()));
  EXPECT_EQ(site.log, "run.log");
  EXPECT_EQ(site.ptu.device, "/dev/ttyUSB1");
  EXPECT_EQ(site.summary, "s.json");
  EXPECT_NE(std::find(changed.begin(), changed.end(), "pointing.th_u_px = 25 (was 40)"), changed.end());
  EXPECT_TRUE(ApplyBundle(b, &site).empty());  // nothing left to change
}

TEST(BundleTest, LoadingNamesTheFieldThatIsWrong) {
  const std::string good = SerializeBundle(MakeBundle(RuntimeModel(), Evaluated()));
  EXPECT_EQ(ErrorOf(good), "");
  EXPECT_NE(ErrorOf("{").find("b.lkb: not a bundle"), std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"lookout-bundle\"", "\"other\"")).find("b.lkb: field 'format'"), std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"version\": 1", "\"version\": 2")).find("field 'version' = 2"), std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"th_u_px\": 25,", "")).find("missing field 'settings.pointing.th_u_px'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"th_u_px\": 25", "\"th_u_px\": \"wide\"")).find("'settings.pointing.th_u_px'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"th_u_px\": 25", "\"th_u_px\": -1")).find("pointing.th_u_px"), std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"rule\": \"predictive\"", "\"rule\": \"sideways\"")).find("settings.pointing.rule"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"th_u_px\": 25", "\"th_u_px\": 25, \"th_v_px\": 3")).find("unknown field 'settings.pointing.th_v_px'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"th_u_px\": 25", "\"th_u_px\": 25, \"device\": \"x\"")).find("'settings.pointing.device'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"laser\": {", "\"laser\": {\"source\": \"log\",")).find("'settings.laser.source' is not a bundled setting"),
            std::string::npos);
  // The model inside keeps its own checks: a changed byte fails its CRC-32.
  EXPECT_NE(ErrorOf(Replace(good, "\"bins\\\": 9", "\"bins\\\": 8")).find("model.lkm"), std::string::npos);
  EXPECT_NE(ErrorOf(Replace(good, "\"kind\": \"weighted\"", "\"kind\": \"classical\"")).find("'model.kind'"),
            std::string::npos);
  // The detector options are checked against the model's HOG (stride: a multiple of its cell).
  EXPECT_NE(ErrorOf(Replace(good, "\"stride\": 8", "\"stride\": 12")).find("stride"), std::string::npos);
  EXPECT_THROW(LoadBundle(testing::ScratchDir("none") / "absent.lkb"), BundleError);
}

}  // namespace
}  // namespace lookout::run
