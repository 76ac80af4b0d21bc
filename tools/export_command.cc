// `lookout export`: one bundle (tools/run/bundle.h) of a weighted model and the runtime
// settings it is evaluated with, and the evaluation figures recorded now: runs of the
// simulated scenarios with exactly those settings (--evaluate), and JSON documents of
// other evaluations (--figures, e.g. `lookout eval --json`).
#include <iostream>
#include <nlohmann/json.hpp>

#include <sstream>

#include "common/atomic_file.h"
#include "common/progress.h"
#include "tools/command.h"
#include "tools/run/bundle.h"
#include "tools/run/robot_config.h"

LOOKOUT_COMMAND(Export, "export", "bundle a model with the runtime settings it was evaluated with (.lkb)") {
  namespace po = lookout::tools::po;
  namespace lr = lookout::run;
  std::string model, config_file, output, crops, evaluate;
  std::vector<std::string> figures;
  double duration = 0;
  po::options_description opts("options");
  opts.add_options()
      ("model", po::value(&model), "FILE: the cascade model (.lkm; default: the shipped runtime model)")
      ("config", po::value(&config_file), "FILE: robot configuration whose bundled keys (grid, camera geometry, detector, PTU, pointing) go in (default: the defaults, configs/robot.example.yml)")
      ("output", po::value(&output)->required(), "FILE: the bundle to write (.lkb)")
      ("evaluate", po::value(&evaluate), "static,moving,...: run these simulated scenarios with the bundle's settings and record their figures")
      ("people-crops", po::value(&crops), "FILE: crop list for --evaluate's simulated camera (identification figures)")
      ("duration", po::value(&duration), "--evaluate: laser time of each run [s] (0: the scenario's; default: the config's)")
      ("figures", po::value(&figures)->composing(), "FILE: a JSON document of figures to record (e.g. lookout eval --json); repeatable");
  lookout::tools::AddSwitch(opts, "quiet", "no progress line");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "export --output FILE.lkb [--model FILE.lkm] [--config FILE] [--evaluate SCENARIOS] [options]", opts, vm))
    return 0;
  lr::RobotConfig settings;
  try {
    if (vm.count("config")) settings = lr::ReadRobotConfig(config_file);
    if (vm.count("duration")) settings.simulator.duration_s = duration;
    settings.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  if (model.empty()) model = !settings.detector_model.empty() ? settings.detector_model : lr::ShippedRuntimeModel().string();

  nlohmann::ordered_json evaluation = nlohmann::ordered_json::object();
  if (!evaluate.empty()) {
    std::vector<std::string> scenarios;
    std::stringstream list(evaluate);
    for (std::string s; std::getline(list, s, ',');) scenarios.push_back(s);
    nlohmann::ordered_json runs = nlohmann::ordered_json::array();
    for (const auto& s : scenarios) {
      lookout::ConsoleProgress console(!vm["quiet"].as<bool>());
      try {
        runs.push_back(lr::EvaluateOnScenario(settings, model, s, crops, console.Callback()));
      } catch (const std::invalid_argument& e) {
        throw lookout::tools::UsageError("--evaluate " + s + ": " + e.what());
      }
      console.Finish();
    }
    evaluation["scenarios"] = runs;
  }
  for (const auto& f : figures) {
    try {
      evaluation["documents"][f] = nlohmann::ordered_json::parse(lookout::ReadFile(f));
    } catch (const nlohmann::json::parse_error& e) {
      throw std::runtime_error(f + ": not a JSON document (" + e.what() + ")");
    }
  }
  const lr::Bundle b = lr::MakeBundle(model, settings, evaluation);
  lr::SaveBundle(output, b);
  std::cout << "wrote " << output << " (" << b.model_name << ", " << lr::BundledSettingsJson(b.settings).size()
            << " sections of settings";
  if (evaluation.contains("scenarios")) std::cout << ", " << evaluation["scenarios"].size() << " scenario runs";
  std::cout << ")\n";
  return 0;
}
