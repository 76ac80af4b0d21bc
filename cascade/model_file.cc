#include "cascade/model_file.h"

#include <boost/crc.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/atomic_file.h"
#include "hogcore/window_channels.h"

namespace lookout::cascade {
namespace {

using nlohmann::json;

uint32_t Crc32(std::string_view s) {
  boost::crc_32_type crc;
  crc.process_bytes(s.data(), s.size());
  return crc.checksum();
}

json HogToJson(const hog::HogOptions& h) {
  return json{{"cell_size", h.cell_size},
              {"bins", h.bins},
              {"block_cells", h.block_cells},
              {"block_stride", h.block_stride},
              {"window_width", h.window_width},
              {"window_height", h.window_height},
              {"spatial_interpolation", h.spatial_interpolation},
              {"gaussian_block_weight", h.gaussian_block_weight},
              {"gamma_correction", h.gamma_correction},
              {"l2hys_clip", h.l2hys_clip}};
}

json StageToJson(const Stage& s) {
  json stumps = json::array();
  for (const Stump& t : s.stumps()) stumps.push_back(json::array({t.feature, t.threshold, t.v1, t.v2}));
  json st{{"alpha", s.alpha()}, {"stumps", std::move(stumps)}};
  if (s.trees()) {
    json splits = json::array();
    for (const Split& t : s.splits()) splits.push_back(json::array({t.feature, t.threshold}));
    st["splits"] = std::move(splits);
  }
  return st;
}

json PayloadOf(const ClassicalCascade& c) {
  json stages = json::array();
  for (const Stage& s : c.stages()) stages.push_back(StageToJson(s));
  const Provenance& p = c.provenance();
  return json{{"hog", HogToJson(c.hog())},
              {"descriptor_size", c.hog().DescriptorSize()},
              {"provenance",
               {{"tool", p.tool}, {"created", p.created}, {"data", p.data},
                {"options", p.options}, {"notes", p.notes}}},
              {"stages", std::move(stages)}};
}

std::string Container(const char* kind, const json& payload, int version) {
  const std::string body = payload.dump(1) + "\n";
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", Crc32(body));
  std::ostringstream out;
  out << kModelMagic << "\nformat " << version << "\nkind " << kind
      << "\npayload-bytes " << body.size() << "\ncrc32 " << crc << "\n\n"
      << body;
  return out.str();
}

// Field access with messages naming the JSON path of what is missing or wrong.
class Reader {
 public:
  explicit Reader(std::string name) : name_(std::move(name)) {}
  [[noreturn]] void Fail(const std::string& what) const {
    throw ModelFileError(name_ + ": " + what);
  }
  const json& Field(const json& obj, const std::string& key, const std::string& path) const {
    if (!obj.is_object()) Fail("field '" + path + "' is not an object");
    auto it = obj.find(key);
    if (it == obj.end()) Fail("missing field '" + Join(path, key) + "'");
    return *it;
  }
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  int Int(const json& v, const std::string& path, int lo, int hi) const {
    if (!v.is_number_integer()) Fail("field '" + path + "' is not an integer");
    const auto x = v.get<long long>();
    if (x < lo || x > hi)
      Fail("field '" + path + "' = " + std::to_string(x) + " outside [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]");
    return static_cast<int>(x);
  }
  float Float(const json& v, const std::string& path) const {
    if (!v.is_number()) Fail("field '" + path + "' is not a number");
    const double d = v.get<double>();
    const float f = static_cast<float>(d);
    if (!std::isfinite(d) || !std::isfinite(f)) Fail("field '" + path + "' is not a finite float");
    return f;
  }
  bool Bool(const json& v, const std::string& path) const {
    if (!v.is_boolean()) Fail("field '" + path + "' is not true/false");
    return v.get<bool>();
  }
  std::string String(const json& v, const std::string& path) const {
    if (!v.is_string()) Fail("field '" + path + "' is not a string");
    return v.get<std::string>();
  }
  const json& Array(const json& v, const std::string& path) const {
    if (!v.is_array()) Fail("field '" + path + "' is not an array");
    return v;
  }

 private:
  std::string name_;
};

hog::HogOptions HogFromJson(const Reader& r, const json& j) {
  hog::HogOptions h;
  auto i = [&](const char* k, int lo, int hi) {
    return r.Int(r.Field(j, k, "hog"), std::string("hog.") + k, lo, hi);
  };
  auto b = [&](const char* k) { return r.Bool(r.Field(j, k, "hog"), std::string("hog.") + k); };
  h.cell_size = i("cell_size", 1, 1024);
  h.bins = i("bins", 1, 360);
  h.block_cells = i("block_cells", 1, 64);
  h.block_stride = i("block_stride", 1, 4096);
  h.window_width = i("window_width", 1, 8192);
  h.window_height = i("window_height", 1, 8192);
  h.spatial_interpolation = b("spatial_interpolation");
  h.gaussian_block_weight = b("gaussian_block_weight");
  h.gamma_correction = b("gamma_correction");
  h.l2hys_clip = r.Float(r.Field(j, "l2hys_clip", "hog"), "hog.l2hys_clip");
  try {
    h.Validate();
  } catch (const std::exception& e) {
    r.Fail(std::string("invalid HOG options: ") + e.what());
  }
  return h;
}

// A stage; `no_trees_version` non-empty: the header's version, which holds no trees.
Stage StageFromJson(const Reader& r, const json& st, const std::string& sp, int dsize,
                    const std::string& no_trees_version) {
  const float alpha = r.Float(r.Field(st, "alpha", sp), sp + ".alpha");
  const json& tj = r.Array(r.Field(st, "stumps", sp), sp + ".stumps");
  if (tj.empty()) r.Fail("field '" + sp + ".stumps' is empty");
  std::vector<Stump> stumps;
  for (size_t i = 0; i < tj.size(); ++i) {
    const std::string tp = sp + ".stumps[" + std::to_string(i) + "]";
    if (!tj[i].is_array() || tj[i].size() != 4)
      r.Fail("field '" + tp + "' is not [feature, threshold, v1, v2]");
    Stump s;
    s.feature = r.Int(tj[i][0], tp + "[0] (feature)", 0, dsize - 1);
    s.threshold = r.Float(tj[i][1], tp + "[1] (threshold)");
    s.v1 = r.Float(tj[i][2], tp + "[2] (v1)");
    s.v2 = r.Float(tj[i][3], tp + "[3] (v2)");
    stumps.push_back(s);
  }
  if (!st.contains("splits")) return Stage(std::move(stumps), alpha);
  if (!no_trees_version.empty())
    r.Fail("field '" + sp + ".splits': trees need format version " +
           std::to_string(kModelFormatVersion) + " or later, the header says " + no_trees_version);
  const json& xj = r.Array(st["splits"], sp + ".splits");
  if (xj.empty() || tj.size() != 2 * xj.size())
    r.Fail("field '" + sp + ".splits' has " + std::to_string(xj.size()) + " trees for " +
           std::to_string(tj.size()) + " leaf stumps (two per tree expected)");
  std::vector<Split> splits;
  for (size_t i = 0; i < xj.size(); ++i) {
    const std::string tp = sp + ".splits[" + std::to_string(i) + "]";
    if (!xj[i].is_array() || xj[i].size() != 2)
      r.Fail("field '" + tp + "' is not [feature, threshold]");
    Split s;
    s.feature = r.Int(xj[i][0], tp + "[0] (feature)", 0, dsize - 1);
    s.threshold = r.Float(xj[i][1], tp + "[1] (threshold)");
    splits.push_back(s);
  }
  return Stage(std::move(splits), std::move(stumps), alpha);
}

}  // namespace

int ModelFormatVersionOf(const ClassicalCascade& c) {
  for (const Stage& s : c.stages())
    if (s.trees()) return kModelFormatVersion;
  return kModelFormatVersionStumps;
}

std::string SerializeModel(const ClassicalCascade& c) {
  return Container("classical", PayloadOf(c), ModelFormatVersionOf(c));
}

std::string SerializeModel(const WeightedCascade& w) {
  json p = PayloadOf(w.classical());
  json beta = json::array();
  for (float b : w.beta()) beta.push_back(b);
  p["weighted"] = json{{"omega_max", w.omega_max()}, {"beta", std::move(beta)}};
  if (w.operating_min_score()) p["weighted"]["operating_min_score"] = *w.operating_min_score();
  if (!w.verifier()) return Container("weighted", p, ModelFormatVersionOf(w.classical()));
  p["verifier"] = json{{"features", kVerifierFeatures},
                       {"descriptor_size", w.verifier()->descriptor_size()},
                       {"stage", StageToJson(w.verifier()->stage())}};
  return Container("weighted", p, kModelFormatVersionVerifier);
}

Model ParseModel(std::string_view bytes, const std::string& name) {
  Reader r(name);
  // Header: fixed lines, then an empty line, then the payload.
  std::vector<std::string> lines;
  size_t pos = 0;
  while (lines.size() < 6) {
    const size_t nl = bytes.find('\n', pos);
    const std::string_view line =
        bytes.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    // The magic is checked first, so that any other file is named for what it is.
    if (lines.empty() && line != kModelMagic &&
        !(nl == std::string_view::npos && kModelMagic.substr(0, line.size()) == line && !line.empty()))
      r.Fail("not a lookout model file (no '" + std::string(kModelMagic) + "' header)");
    if (nl == std::string_view::npos) r.Fail("truncated: the file ends inside its header");
    lines.emplace_back(line);
    pos = nl + 1;
  }
  if (lines[0] != kModelMagic)
    r.Fail("not a lookout model file (no '" + std::string(kModelMagic) + "' header)");
  auto value = [&](int i, const std::string& key) {
    if (lines[i].rfind(key + " ", 0) != 0) r.Fail("header line " + std::to_string(i + 1) + ": expected '" + key + " ...'");
    return lines[i].substr(key.size() + 1);
  };
  const std::string version = value(1, "format");
  if (version != std::to_string(kModelFormatVersionVerifier) &&
      version != std::to_string(kModelFormatVersion) &&
      version != std::to_string(kModelFormatVersionStumps))
    r.Fail("format version " + version + "; this build reads versions " +
           std::to_string(kModelFormatVersionStumps) + " to " +
           std::to_string(kModelFormatVersionVerifier));
  const bool may_have_trees = version != std::to_string(kModelFormatVersionStumps);
  const bool may_have_verifier = version == std::to_string(kModelFormatVersionVerifier);
  const std::string kind = value(2, "kind");
  if (kind != "classical" && kind != "weighted")
    r.Fail("unknown model kind '" + kind + "' (expected classical or weighted)");
  const std::string size_text = value(3, "payload-bytes");
  size_t expected = 0;
  try {
    expected = std::stoull(size_text);
  } catch (...) {
    r.Fail("header: payload-bytes '" + size_text + "' is not a number");
  }
  const std::string crc_text = value(4, "crc32");
  if (!lines[5].empty()) r.Fail("header: expected an empty line after crc32");
  const std::string_view body = bytes.substr(pos);
  if (body.size() < expected)
    r.Fail("truncated: header says " + std::to_string(expected) + " payload bytes, file holds " +
           std::to_string(body.size()));
  if (body.size() > expected)
    r.Fail("corrupted: " + std::to_string(body.size() - expected) +
           " bytes after the payload the header announces");
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", Crc32(body));
  if (crc_text != crc)
    r.Fail("corrupted: checksum mismatch (header crc32 " + crc_text + ", payload crc32 " + crc + ")");

  json j;
  try {
    j = json::parse(body);
  } catch (const std::exception& e) {
    r.Fail(std::string("corrupted payload (JSON): ") + e.what());
  }
  const hog::HogOptions hog = HogFromJson(r, r.Field(j, "hog", ""));
  const int dsize = hog.DescriptorSize();
  r.Int(r.Field(j, "descriptor_size", ""), "descriptor_size", dsize, dsize);
  Provenance prov;
  const json& pj = r.Field(j, "provenance", "");
  prov.tool = r.String(r.Field(pj, "tool", "provenance"), "provenance.tool");
  prov.created = r.String(r.Field(pj, "created", "provenance"), "provenance.created");
  prov.data = r.String(r.Field(pj, "data", "provenance"), "provenance.data");
  prov.options = r.String(r.Field(pj, "options", "provenance"), "provenance.options");
  prov.notes = r.String(r.Field(pj, "notes", "provenance"), "provenance.notes");

  const json& sj = r.Array(r.Field(j, "stages", ""), "stages");
  std::vector<Stage> stages;
  for (size_t k = 0; k < sj.size(); ++k)
    stages.push_back(StageFromJson(r, sj[k], "stages[" + std::to_string(k) + "]", dsize,
                                   may_have_trees ? "" : version));
  Model m;
  m.classical = ClassicalCascade(hog, std::move(stages), prov);
  const bool has_weighted = j.contains("weighted");
  if (kind == "classical") {
    if (has_weighted) r.Fail("kind is classical but the payload holds a 'weighted' section");
    if (j.contains("verifier")) r.Fail("kind is classical but the payload holds a 'verifier' section");
    return m;
  }
  const json& wj = r.Field(j, "weighted", "");
  const float omega_max = r.Float(r.Field(wj, "omega_max", "weighted"), "weighted.omega_max");
  const json& bj = r.Array(r.Field(wj, "beta", "weighted"), "weighted.beta");
  if (bj.size() != m.classical.num_stages())
    r.Fail("field 'weighted.beta' has " + std::to_string(bj.size()) + " values for " +
           std::to_string(m.classical.num_stages()) + " stages");
  std::vector<float> beta;
  for (size_t l = 0; l < bj.size(); ++l)
    beta.push_back(r.Float(bj[l], "weighted.beta[" + std::to_string(l) + "]"));
  try {
    m.weighted = WeightedCascade(m.classical, std::move(beta));
  } catch (const std::exception& e) {
    r.Fail(e.what());
  }
  if (wj.contains("operating_min_score")) {
    const float op = r.Float(wj["operating_min_score"], "weighted.operating_min_score");
    try {
      m.weighted = m.weighted->WithOperatingMinScore(op);
    } catch (const std::exception& e) {
      r.Fail("field 'weighted.operating_min_score': " + std::string(e.what()));
    }
  }
  if (m.weighted->omega_max() != omega_max)
    r.Fail("field 'weighted.omega_max' = " + std::to_string(omega_max) +
           " does not match the stages' sum of positive values " +
           std::to_string(m.weighted->omega_max()));
  if (j.contains("verifier")) {
    if (!may_have_verifier)
      r.Fail("field 'verifier': a verification stage needs format version " +
             std::to_string(kModelFormatVersionVerifier) + ", the header says " + version);
    const json& vj = r.Field(j, "verifier", "");
    const std::string features = r.String(r.Field(vj, "features", "verifier"), "verifier.features");
    if (features != kVerifierFeatures)
      r.Fail("field 'verifier.features' = '" + features + "'; this build reads '" +
             std::string(kVerifierFeatures) + "'");
    const int vsize = hog::WindowChannelsDescriptorSize(hog);
    r.Int(r.Field(vj, "descriptor_size", "verifier"), "verifier.descriptor_size", vsize, vsize);
    Stage stage = StageFromJson(r, r.Field(vj, "stage", "verifier"), "verifier.stage", vsize, "");
    const std::optional<float> op = m.weighted->operating_min_score();
    try {
      m.weighted = m.weighted->WithVerifier(ColourVerifier(hog, std::move(stage)));
      // The operating point of a verified model is on the verified scores: kept as read.
      if (op) m.weighted = m.weighted->WithOperatingMinScore(*op);
    } catch (const std::exception& e) {
      r.Fail("field 'verifier': " + std::string(e.what()));
    }
  }
  m.kind = CascadeRule::kWeighted;
  return m;
}

void SaveModel(const std::filesystem::path& path, const ClassicalCascade& c) {
  WriteFileAtomically(path, SerializeModel(c));
}

void SaveModel(const std::filesystem::path& path, const WeightedCascade& w) {
  WriteFileAtomically(path, SerializeModel(w));
}

Model LoadModel(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = ReadFile(path);
  } catch (const std::exception& e) {
    throw ModelFileError(e.what());
  }
  return ParseModel(bytes, path.string());
}

WeightedCascade LoadWeightedModel(const std::filesystem::path& path) {
  Model m = LoadModel(path);
  if (!m.weighted)
    throw ModelFileError(path.string() +
                         ": holds a classical cascade; convert it first (lookout convert)");
  return *m.weighted;
}

}  // namespace lookout::cascade
