// `lookout inspect`: what a model (.lkm) or bundle (.lkb) holds: provenance, HOG options,
// stages, and for a bundle its settings and evaluation figures (tools/run/bundle.h).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "tools/command.h"
#include "tools/run/bundle.h"

namespace {

using nlohmann::ordered_json;

std::string Value(const ordered_json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// "prefix.key = value" for every leaf of an object (arrays of objects by index).
void PrintLeaves(const ordered_json& j, const std::string& prefix) {
  if (j.is_object() && !j.empty()) {
    for (const auto& [k, v] : j.items()) PrintLeaves(v, prefix.empty() ? k : prefix + "." + k);
  } else if (j.is_array() && !j.empty() && j.front().is_object()) {
    for (size_t i = 0; i < j.size(); ++i) PrintLeaves(j[i], prefix + "[" + std::to_string(i) + "]");
  } else {
    std::cout << "  " << prefix << " = " << Value(j) << "\n";
  }
}

void PrintModel(const ordered_json& m) {
  std::cout << "model: " << Value(m["kind"]) << " cascade (model format " << m["format_version"] << "), "
            << m["num_stages"] << " stages, " << m["num_stumps"] << " stumps";
  if (m.contains("omega_max")) std::cout << ", omega_max " << Value(m["omega_max"]);
  if (m.contains("operating_min_score"))
    std::cout << ", operating point: score >= " << Value(m["operating_min_score"]);
  std::cout << "\nhog:\n";
  PrintLeaves(m["hog"], "hog");
  std::cout << "  descriptor_size = " << m["descriptor_size"] << "\nstages:\n  stage  stumps  alpha"
            << (m.contains("omega_max") ? "        beta" : "") << "\n";
  for (const auto& s : m["stages"]) {
    std::printf("  %5d  %6d%s  %-11s", s["stage"].get<int>(), s["stumps"].get<int>(),
                s.contains("trees") ? " trees" : "", Value(s["alpha"]).c_str());
    if (s.contains("beta")) std::printf("  %s", Value(s["beta"]).c_str());
    std::printf("\n");
  }
  std::fflush(stdout);
  if (m.contains("verifier")) {
    const auto& v = m["verifier"];
    std::cout << "verifier: " << v["weak"] << (v["trees"].get<bool>() ? " trees" : " stumps") << " on "
              << Value(v["features"]) << " (" << v["descriptor_size"] << " values), "
              << v["leaves_on_colour_cells"] << " leaves on the colour cells\n";
  }
  std::cout << "provenance:\n";
  PrintLeaves(m["provenance"], "provenance");
}

}  // namespace

LOOKOUT_COMMAND(Inspect, "inspect", "show what a model (.lkm) or bundle (.lkb) holds") {
  namespace po = lookout::tools::po;
  std::string file;
  bool json = false;
  po::options_description opts("options");
  opts.add_options()("file", po::value(&file)->required(), "FILE: a model (.lkm) or a bundle (.lkb)");
  lookout::tools::AddSwitch(opts, "json", "print one JSON document instead of text", &json);
  po::positional_options_description pos;
  pos.add("file", 1);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "inspect FILE [--json]", opts, vm, &pos)) return 0;
  const ordered_json d = lookout::run::DescribeFile(file);
  if (json) {
    std::cout << d.dump(2) << "\n";
    return 0;
  }
  if (d["type"] == "model") {
    std::cout << file << ": model\n";
    PrintModel(d["model"]);
    return 0;
  }
  std::cout << file << ": bundle (" << Value(d["format"]) << " version " << d["version"] << ")\n"
            << "  tool = " << Value(d["tool"]) << "\n  created = " << Value(d["created"]) << "\n"
            << "  model_name = " << Value(d["model_name"]) << "\n";
  PrintModel(d["model"]);
  std::cout << "settings:\n";
  PrintLeaves(d["settings"], "");
  std::cout << "evaluation:\n";
  if (d["evaluation"].empty()) std::cout << "  (none recorded)\n";
  else PrintLeaves(d["evaluation"], "");
  return 0;
}
