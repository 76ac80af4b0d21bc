// Bundles (.lkb): one file that carries a trained model together with the runtime settings
// it was evaluated with, written by `lookout export`, consumed by `lookout run --bundle`
// (or detector.bundle in a robot configuration), shown by `lookout inspect`
// (docs/MODEL_FORMAT.md, "Bundles").
//
// A bundle is one JSON document, versioned:
//   format      "lookout-bundle"
//   version     kBundleFormatVersion (a newer one is refused: this program cannot know
//               what its new fields mean)
//   tool, created   the program that exported it and when (UTC; SOURCE_DATE_EPOCH holds)
//   model       {name, kind, lkm}: the .lkm file verbatim, its own header, CRC-32 and
//               validation included (cascade/model_file.h), so the model inside is byte
//               for byte the file that was evaluated
//   settings    {section: {key: value}}: every RobotConfigKeys() key marked `bundled`
//               (grid, camera geometry, detector options, PTU limits and resolution,
//               pointing and fusion), with the meaning and units of the robot YAML (angles
//               in degrees). Every one must be present: a bundle states each value it was
//               evaluated with, so it never depends on this program's defaults (the ones of
//               `run --scenario` and `run --config` included).
//   evaluation  {...}: figures recorded at export (scenario runs, eval documents)
// Loading checks all of it; any failure throws BundleError naming the file and the field
// (settings.pointing.th_u_px, model.lkm: ...). Saving is atomic (WriteFileAtomically).
// Plain functions over values; thread-safe.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cascade/model_file.h"
#include "common/progress.h"
#include "tools/run/robot_config.h"

namespace lookout::run {

inline constexpr int kBundleFormatVersion = 1;
inline constexpr std::string_view kBundleFormat = "lookout-bundle";

class BundleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Bundle {
  std::string tool;         // e.g. "lookout 0.1.0 export"
  std::string created;      // UTC, ISO 8601 (cascade::Provenance::NowUtc)
  std::string model_name;   // the model file's stem at export (the detector's name)
  std::string model_bytes;  // the .lkm file, verbatim
  cascade::Model model;     // model_bytes, parsed
  // The bundled keys are the bundle's; every other field is RobotConfig{}'s and unused.
  RobotConfig settings;
  nlohmann::ordered_json evaluation = nlohmann::ordered_json::object();
};

// A bundle of the model file (read and validated here) and the bundled keys of
// `settings`; tool and created are this program and now.
Bundle MakeBundle(const std::filesystem::path& model_file, const RobotConfig& settings,
                  nlohmann::ordered_json evaluation = nlohmann::ordered_json::object());

std::string SerializeBundle(const Bundle& bundle);
// `name` prefixes the messages (the file name).
Bundle ParseBundle(std::string_view bytes, const std::string& name = "bundle");
void SaveBundle(const std::filesystem::path& path, const Bundle& bundle);
Bundle LoadBundle(const std::filesystem::path& path);

// Sets the bundled keys of `config` to the bundle's. Returns one line per key whose value
// changed, "pointing.rule = predictive (was paper)", for the run's notes.
std::vector<std::string> ApplyBundle(const Bundle& bundle, RobotConfig* config);

// When config->detector_bundle names a bundle: loads it and applies it (ApplyBundle).
// `lookout run` calls this after reading --config / --scenario and before its flags,
// so that the flags still override. Throws BundleError.
std::vector<std::string> ResolveBundle(RobotConfig* config);

// The bundled keys of `config`: {section: {key: value}}, values as in the robot YAML.
nlohmann::ordered_json BundledSettingsJson(const RobotConfig& config);

// The evaluation figures of one simulated scenario run with `settings` (its bundled keys)
// and the model file: the scenario, seed, duration, crops, and the run summary's
// fractions and counts. `people_crops` empty: no people in the frames (no identification).
nlohmann::ordered_json EvaluateOnScenario(const RobotConfig& settings, const std::filesystem::path& model_file,
                                          const std::string& scenario, const std::string& people_crops,
                                          const ProgressCallback& progress = {});

// What a model holds: kind, HOG options, descriptor size, stages (stumps, alpha, beta),
// omega_max, provenance.
nlohmann::ordered_json DescribeModel(const cascade::Model& model);
// What a model (.lkm) or bundle file holds: {"file", "type": "model" | "bundle", ...};
// a bundle adds its format, version, tool, created, settings and evaluation, and its
// model's description. Throws cascade::ModelFileError or BundleError naming the file.
nlohmann::ordered_json DescribeFile(const std::filesystem::path& path);

}  // namespace lookout::run
