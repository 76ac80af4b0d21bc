#include "tools/run/bundle.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <map>

#include "cascade/provenance.h"
#include "common/atomic_file.h"
#include "common/version.h"
#include "datasets/scenario.h"
#include "tools/run/robot_session.h"

namespace lookout::run {
namespace {

using json = nlohmann::ordered_json;
using nlohmann::ordered_json;

// A value as the robot YAML writes it (RobotConfigKey::write), as JSON: sequences become
// arrays, quoted scalars strings, plain ones booleans, integers or numbers when they read
// as such, else strings.
ordered_json JsonOfYaml(const YAML::Node& n) {
  if (n.IsSequence()) {
    ordered_json a = ordered_json::array();
    for (const auto& e : n) a.push_back(JsonOfYaml(e));
    return a;
  }
  if (n.IsNull()) return nullptr;
  const std::string s = n.Scalar();
  if (n.Tag() == "!") return s;  // quoted: a string whatever it looks like
  if (s == "true") return true;
  if (s == "false") return false;
  const char* end = s.data() + s.size();
  long long i = 0;
  if (auto r = std::from_chars(s.data(), end, i); r.ec == std::errc() && r.ptr == end) return i;
  double d = 0;
  if (auto r = std::from_chars(s.data(), end, d); r.ec == std::errc() && r.ptr == end) return d;
  return s;
}

[[noreturn]] void Fail(const std::string& name, const std::string& what) {
  throw BundleError(name + ": " + what);
}

const json& Field(const std::string& name, const json& obj, const std::string& key, const std::string& path) {
  const auto it = obj.find(key);
  if (it == obj.end()) Fail(name, "missing field '" + path + "'");
  return *it;
}
std::string StringField(const std::string& name, const json& obj, const std::string& key, const std::string& path) {
  const json& v = Field(name, obj, key, path);
  if (!v.is_string()) Fail(name, "field '" + path + "' is not a string");
  return v.get<std::string>();
}

const char* KindName(cascade::CascadeRule k) {
  return k == cascade::CascadeRule::kWeighted ? "weighted" : "classical";
}

// The bundled keys of `from` set on `to`; one line per key that changed.
std::vector<std::string> CopyBundledKeys(const RobotConfig& from, RobotConfig* to) {
  std::vector<std::string> changed;
  for (const auto& k : RobotConfigKeys()) {
    if (!k.bundled || k.deprecated) continue;
    const std::string was = k.write(*to), value = k.write(from);
    if (was == value) continue;
    k.read(*to, YAML::Load(value));
    changed.push_back(k.section + "." + k.key + " = " + value + " (was " + was + ")");
  }
  return changed;
}

}  // namespace

ordered_json BundledSettingsJson(const RobotConfig& config) {
  ordered_json s = ordered_json::object();
  for (const auto& k : RobotConfigKeys()) {
    if (!k.bundled || k.deprecated) continue;
    s[k.section][k.key] = JsonOfYaml(YAML::Load(k.write(config)));
  }
  return s;
}

Bundle MakeBundle(const std::filesystem::path& model_file, const RobotConfig& settings, ordered_json evaluation) {
  Bundle b;
  b.tool = std::string(kProgramVersion) + " export";
  b.created = cascade::Provenance::NowUtc();
  b.model_name = model_file.stem().string();
  b.model_bytes = ReadFile(model_file);
  b.model = cascade::ParseModel(b.model_bytes, model_file.string());
  CopyBundledKeys(settings, &b.settings);
  b.evaluation = std::move(evaluation);
  return b;
}

std::string SerializeBundle(const Bundle& b) {
  ordered_json j;
  j["format"] = kBundleFormat;
  j["version"] = kBundleFormatVersion;
  j["tool"] = b.tool;
  j["created"] = b.created;
  j["model"] = {{"name", b.model_name}, {"kind", KindName(b.model.kind)}, {"lkm", b.model_bytes}};
  j["settings"] = BundledSettingsJson(b.settings);
  j["evaluation"] = b.evaluation;
  return j.dump(1) + "\n";
}

Bundle ParseBundle(std::string_view bytes, const std::string& name) {
  json j;
  try {
    j = json::parse(bytes);
  } catch (const json::parse_error& e) {
    Fail(name, std::string("not a bundle (JSON: ") + e.what() + ")");
  }
  if (!j.is_object()) Fail(name, "not a bundle (the document is not a JSON object)");
  if (const auto f = j.find("format"); f == j.end() || *f != kBundleFormat)
    Fail(name, "field 'format' is not \"" + std::string(kBundleFormat) + "\" (not a bundle)");
  const json& version = Field(name, j, "version", "version");
  if (!version.is_number_integer()) Fail(name, "field 'version' is not an integer");
  if (version.get<long long>() != kBundleFormatVersion)
    Fail(name, "field 'version' = " + version.dump() + ": this program reads version " +
                   std::to_string(kBundleFormatVersion));
  Bundle b;
  b.tool = StringField(name, j, "tool", "tool");
  b.created = StringField(name, j, "created", "created");
  const json& model = Field(name, j, "model", "model");
  if (!model.is_object()) Fail(name, "field 'model' is not an object");
  b.model_name = StringField(name, model, "name", "model.name");
  b.model_bytes = StringField(name, model, "lkm", "model.lkm");
  try {
    b.model = cascade::ParseModel(b.model_bytes, name + ": model.lkm");
  } catch (const cascade::ModelFileError& e) {
    throw BundleError(e.what());
  }
  const std::string kind = StringField(name, model, "kind", "model.kind");
  if (kind != KindName(b.model.kind))
    Fail(name, "field 'model.kind' = " + kind + " but model.lkm holds a " + KindName(b.model.kind) + " cascade");

  const json& settings = Field(name, j, "settings", "settings");
  if (!settings.is_object()) Fail(name, "field 'settings' is not an object");
  const auto& keys = RobotConfigKeys();
  for (const auto& [section, values] : settings.items()) {
    if (!values.is_object()) Fail(name, "field 'settings." + section + "' is not an object");
    for (const auto& [key, value] : values.items()) {
      const std::string path = "settings." + section + "." + key;
      // Init-captures: clang 14 cannot capture structured bindings themselves.
      const auto it = std::find_if(keys.begin(), keys.end(),
                                   [&s = section, &n = key](const RobotConfigKey& k) {
        return k.section == s && k.key == n && !k.deprecated;
      });
      if (it == keys.end()) Fail(name, "unknown field '" + path + "'");
      if (!it->bundled) Fail(name, "field '" + path + "' is not a bundled setting (it names the site)");
      try {
        it->read(b.settings, YAML::Load(value.dump()));  // JSON is YAML
      } catch (const YAML::Exception&) {
        Fail(name, "field '" + path + "' = " + value.dump() + " has the wrong type");
      } catch (const std::invalid_argument& e) {
        Fail(name, "field '" + path + "' = " + value.dump() + ": " + e.what());
      }
    }
  }
  for (const auto& k : keys) {
    if (!k.bundled || k.deprecated) continue;
    const auto s = settings.find(k.section);
    if (s == settings.end() || !s->contains(k.key))
      Fail(name, "missing field 'settings." + k.section + "." + k.key + "' (a bundle states every setting)");
  }
  try {
    b.settings.Validate();
  } catch (const std::invalid_argument& e) {
    Fail(name, std::string("settings: ") + e.what());
  }
  try {
    // The detector options against the model's own HOG (its window and cell size).
    b.settings.detector.Validate(b.model.classical.hog());
  } catch (const std::invalid_argument& e) {
    Fail(name, std::string("settings.detector: ") + e.what());
  }
  b.evaluation = j.contains("evaluation") ? j["evaluation"] : json::object();
  if (!b.evaluation.is_object()) Fail(name, "field 'evaluation' is not an object");
  return b;
}

void SaveBundle(const std::filesystem::path& path, const Bundle& bundle) {
  WriteFileAtomically(path, SerializeBundle(bundle));
}

Bundle LoadBundle(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = ReadFile(path);
  } catch (const std::runtime_error& e) {
    throw BundleError(e.what());
  }
  return ParseBundle(bytes, path.string());
}

std::vector<std::string> ApplyBundle(const Bundle& bundle, RobotConfig* config) {
  return CopyBundledKeys(bundle.settings, config);
}

std::vector<std::string> ResolveBundle(RobotConfig* config) {
  if (config->detector_bundle.empty()) return {};
  return ApplyBundle(LoadBundle(config->detector_bundle), config);
}

ordered_json EvaluateOnScenario(const RobotConfig& settings, const std::filesystem::path& model_file,
                                const std::string& scenario, const std::string& people_crops,
                                const ProgressCallback& progress) {
  RobotConfig c = SimulatedRobot(scenario);
  CopyBundledKeys(settings, &c);
  c.simulator.seed = settings.simulator.seed;
  c.simulator.duration_s = settings.simulator.duration_s;
  c.detector_model = model_file.string();
  c.people_crops = people_crops;
  const SessionResult r = RunRobotSession(c, progress);
  const json& s = r.summary_json;
  ordered_json e;
  e["scenario"] = scenario;
  e["seed"] = c.simulator.seed;
  e["duration_s"] = c.simulator.duration_s;
  e["people_crops"] = people_crops;
  for (const char* k : {"cycles", "camera_frames", "scored_cycles", "target_correct_fraction",
                        "target_in_view_fraction", "identified_fraction", "identification_frames",
                        "ptu_failures", "pan_commands", "sim_seconds"})
    e[k] = s.at(k);
  return e;
}

ordered_json DescribeModel(const cascade::Model& m) {
  ordered_json d;
  d["kind"] = KindName(m.kind);
  d["format_version"] = cascade::ModelFormatVersionOf(m.classical);
  const hog::HogOptions& h = m.classical.hog();
  d["hog"] = {{"window_width", h.window_width},
              {"window_height", h.window_height},
              {"cell_size", h.cell_size},
              {"bins", h.bins},
              {"block_cells", h.block_cells},
              {"block_stride", h.block_stride},
              {"spatial_interpolation", h.spatial_interpolation},
              {"gaussian_block_weight", h.gaussian_block_weight},
              {"gamma_correction", h.gamma_correction},
              {"l2hys_clip", h.l2hys_clip}};
  d["descriptor_size"] = h.DescriptorSize();
  ordered_json stages = ordered_json::array();
  size_t stumps = 0;
  for (size_t i = 0; i < m.classical.num_stages(); ++i) {
    const cascade::Stage& s = m.classical.stages()[i];
    ordered_json st = {{"stage", i + 1}, {"stumps", s.size()}, {"alpha", s.alpha()}};
    if (s.trees()) st["trees"] = true;
    if (m.weighted) st["beta"] = m.weighted->beta()[i];
    stages.push_back(st);
    stumps += s.size();
  }
  d["num_stages"] = m.classical.num_stages();
  d["num_stumps"] = stumps;
  if (m.weighted) d["omega_max"] = m.weighted->omega_max();
  if (m.weighted && m.weighted->operating_min_score())
    d["operating_min_score"] = *m.weighted->operating_min_score();
  d["stages"] = stages;
  if (m.weighted && m.weighted->verifier()) {
    const cascade::ColourVerifier& v = *m.weighted->verifier();
    int channel_leaves = 0;
    for (const cascade::Stump& t : v.stage().stumps()) channel_leaves += t.feature >= h.DescriptorSize();
    d["format_version"] = cascade::kModelFormatVersionVerifier;
    d["verifier"] = {{"features", cascade::kVerifierFeatures},
                     {"descriptor_size", v.descriptor_size()},
                     {"weak", v.stage().size()},
                     {"trees", v.stage().trees()},
                     {"leaves_on_colour_cells", channel_leaves}};
  }
  const cascade::Provenance& p = m.classical.provenance();
  d["provenance"] = {{"tool", p.tool}, {"created", p.created}, {"data", p.data},
                     {"options", p.options}, {"notes", p.notes}};
  return d;
}

ordered_json DescribeFile(const std::filesystem::path& path) {
  const std::string bytes = ReadFile(path);
  ordered_json d;
  d["file"] = path.string();
  if (bytes.rfind(cascade::kModelMagic, 0) == 0) {
    d["type"] = "model";
    d["model"] = DescribeModel(cascade::ParseModel(bytes, path.string()));
    return d;
  }
  const Bundle b = ParseBundle(bytes, path.string());
  d["type"] = "bundle";
  d["format"] = kBundleFormat;
  d["version"] = kBundleFormatVersion;
  d["tool"] = b.tool;
  d["created"] = b.created;
  d["model_name"] = b.model_name;
  d["model"] = DescribeModel(b.model);
  d["settings"] = BundledSettingsJson(b.settings);
  d["evaluation"] = b.evaluation;
  return d;
}

}  // namespace lookout::run
