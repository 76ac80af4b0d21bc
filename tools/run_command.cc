// `lookout run`: the robot runtime (laser -> tracks -> pointing -> camera -> fusion).
#include <iostream>
#include <sstream>

#include "common/progress.h"
#include "tools/run/bundle.h"
#include "tools/run/robot_config.h"
#include "tools/run/robot_session.h"
#include "tools/command.h"
#include "tools/interrupt.h"

LOOKOUT_COMMAND(Run, "run", "run the robot loop: laser tracks, PTU pointing, camera fusion") {
  namespace po = lookout::tools::po;
  namespace lp = lookout::pointing;
  namespace lr = lookout::run;
  po::options_description opts("options");
  std::string config_file, scenario, crops, json, summary, render, rule, column_model, ptu, leg_model,
      target_choice;
  unsigned long seed = 1;
  double duration = 0, max_coast = 0, min_speed = 0, margin = 0, resolution = 0, ptu_speed = 0,
         ptu_accel = 0, deadband = 0, anticipation = 0, walker_memory = 0, min_span = 0, heir_gate = 0,
         min_person_score = 0;
  opts.add_options()
      ("config", po::value(&config_file), "FILE: robot configuration (YAML; lookout run --print-config writes every key)")
      ("scenario", po::value(&scenario), "static|moving|crowded|loop: the simulated robot (simulator, its camera, emulated PTU, shipped model)")
      ("people-crops", po::value(&crops), "FILE: crop list (as in ../shared/datasets) for the simulated camera")
      ("jsonl", po::value(&json), "FILE: per-cycle JSON lines, written as the run goes ('-': stdout)")
      ("summary", po::value(&summary), "FILE: the summary, one JSON document ('-': stdout)")
      ("render", po::value(&render), "DIR: folder for side-by-side PNG renders")
      ("rule", po::value(&rule), "pointing rule: paper|predictive (overrides the config)")
      ("column-model", po::value(&column_model), "linear|pinhole (overrides the config)")
      ("seed", po::value(&seed), "simulator seed (overrides the config)")
      ("duration", po::value(&duration), "laser time to run [s] (0: the scenario's)")
      ("ptu", po::value(&ptu), "PTU device, or 'emulator'")
      ("model", po::value<std::string>(), "FILE: pedestrian cascade model (.lkm; default: the shipped runtime model)")
      ("peer", po::value<std::string>(), "use a peer detector instead: opencv-default | dt-svm")
      ("bundle", po::value<std::string>(), "FILE: a bundle (lookout export): its model, and its settings replace the configuration's bundled keys (the flags below still override)")
      ("target-max-coast", po::value(&max_coast), "a track unmeasured longer is no target [s] (overrides the config)")
      ("target-min-speed", po::value(&min_speed), "slower tracks are no target [m/s] (overrides the config)")
      ("target-min-span", po::value(&min_span), "a new track must have moved this long to be a target [s] (overrides the config)")
      ("target-switch-margin", po::value(&margin), "keep the target unless another is nearer by more [m] (overrides the config)")
      ("target-heir-gate", po::value(&heir_gate), "a new track this close to where a lost candidate was last measured is that walker [m] (0: off; overrides the config)")
      ("leg-model", po::value(&leg_model), "FILE: leg classifier (.lkleg, e.g. models/legs_v1.lkleg): each moving object's person_score, for --target-choice person (overrides laser.leg_model)")
      ("target-choice", po::value(&target_choice), "nearest|person: the nearest candidate, or the nearest whose person score passes --target-min-person-score, else the nearest (overrides the config)")
      ("target-min-person-score", po::value(&min_person_score), "--target-choice person: a track's person score must reach this (0: legs_v1's decision threshold; overrides the config)")
      ("ptu-speed", po::value(&ptu_speed), "pan speed [steps/s] (PS; overrides the config)")
      ("ptu-acceleration", po::value(&ptu_accel), "pan acceleration [steps/s^2] (PA; overrides the config)")
      ("anticipation", po::value(&anticipation), "predictive rule: how far ahead to anticipate a switch of target [s] (0: off; overrides the config)")
      ("walker-memory", po::value(&walker_memory), "how long to remember a walker the laser lost at its view's edge [s] (0: off; overrides the config)")
      ("deadband", po::value(&deadband), "predictive rule: re-aim beyond this fraction of FOV/2 (overrides the config)")
      ("resolution", po::value(&resolution),
       ("grid cell side [m] (overrides the config; runtime default " +
        (std::ostringstream() << lr::RuntimeGrid().grid.resolution_m).str() + ")").c_str());
  lookout::tools::AddSwitch(opts, "leave-for-next", "predictive rule: leave the target for a firm coming one (default: the config's)");
  lookout::tools::AddSwitch(opts, "roi", "search only the laser-guided strip, not whole frames (default: the config's)");
  lookout::tools::AddSwitch(opts, "print-config", "write the configuration this run would use as YAML (every key; with neither --config nor --scenario: the defaults, configs/robot.example.yml) and exit");
  lookout::tools::AddSwitch(opts, "quiet", "no progress line");
  const std::vector<lookout::tools::DeprecatedFlag> deprecated = {
      {"json", "jsonl", "per-cycle JSON lines", nullptr}};
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(
          argc, argv, "run (--config FILE | --scenario static|moving|crowded|loop) [options]", opts, vm,
          nullptr, deprecated))
    return 0;
  const bool print = vm["print-config"].as<bool>();
  lookout::tools::RequireOneOf(vm, {"config", "scenario"}, /*allow_none=*/print);

  lr::RobotConfig c;
  try {
    // --scenario and --config start from the same defaults, RobotConfig{}.
    if (vm.count("config")) c = lr::ReadRobotConfig(config_file);
    if (vm.count("scenario")) c = lr::SimulatedRobot(scenario);
    lookout::tools::RequireOneOf(vm, {"model", "peer", "bundle"}, /*allow_none=*/true);
    if (vm.count("model") || vm.count("peer") || vm.count("bundle")) {
      c.detector_model.clear();
      c.detector_peer.clear();
      c.detector_bundle.clear();
    }
    if (vm.count("model")) c.detector_model = vm["model"].as<std::string>();
    if (vm.count("peer")) c.detector_peer = vm["peer"].as<std::string>();
    if (vm.count("bundle")) c.detector_bundle = vm["bundle"].as<std::string>();
    // A bundle (--bundle or detector.bundle) sets the settings it was evaluated with,
    // over the configuration's; the flags below override it.
    for (const auto& n : lr::ResolveBundle(&c)) std::cerr << "note: bundle " << c.detector_bundle << ": " << n << "\n";
    if (vm.count("seed")) c.simulator.seed = seed;
    if (vm.count("duration")) c.simulator.duration_s = duration;
    if (vm.count("people-crops")) c.people_crops = crops;
    if (vm.count("jsonl")) c.json = json;
    if (vm.count("summary")) c.summary = summary;
    if (vm.count("render")) c.render = render;
    if (vm.count("rule")) c.runtime.planner.rule = lp::ParsePointingRule(rule);
    if (vm.count("column-model")) c.runtime.camera.column_model = lp::ParseColumnModel(column_model);
    if (vm.count("ptu")) c.ptu.device = ptu;
    if (vm["roi"].as<bool>()) c.runtime.roi_detection = true;
    if (vm["no-roi"].as<bool>()) c.runtime.roi_detection = false;
    if (vm.count("resolution")) c.grid.grid.resolution_m = resolution;
    if (vm.count("ptu-speed")) c.ptu.pan_speed_steps = ptu_speed;
    if (vm.count("ptu-acceleration")) c.ptu.pan_acceleration_steps = ptu_accel;
    if (vm.count("anticipation")) c.runtime.anticipation_s = anticipation;
    if (vm.count("deadband")) c.runtime.planner.deadband_fraction = deadband;
    if (vm.count("walker-memory")) {
      if (!(walker_memory >= 0)) throw std::invalid_argument("--walker-memory must be >= 0");
      c.runtime.walker_memory = walker_memory > 0;
      if (walker_memory > 0) c.runtime.memory.hold_s = walker_memory;
    }
    if (vm["leave-for-next"].as<bool>()) c.runtime.leave_for_next = true;
    if (vm["no-leave-for-next"].as<bool>()) c.runtime.leave_for_next = false;
    if (vm.count("target-max-coast")) c.runtime.target_max_coast_s = max_coast;
    if (vm.count("target-min-speed")) c.runtime.target_min_speed_mps = min_speed;
    if (vm.count("target-min-span")) c.runtime.target_speed_min_span_s = min_span;
    if (vm.count("target-heir-gate")) c.runtime.target_heir_gate_m = heir_gate;
    if (vm.count("target-switch-margin")) c.runtime.target_switch_margin_m = margin;
    if (vm.count("leg-model")) c.leg_model = leg_model;
    if (vm.count("target-choice")) {
      try {
        c.runtime.target_choice = lp::ParseTargetChoice(target_choice);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("--target-choice " + target_choice + ": expected nearest or person");
      }
    }
    if (vm.count("target-min-person-score")) c.runtime.target_min_person_score = min_person_score;
    c.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  if (print) {
    std::cout << lr::DumpRobotConfig(c);
    return 0;
  }

  // SIGINT / SIGTERM end the run after the cycle in progress; the lines written so far
  // and the summary stay (a second signal ends the program at once).
  lookout::ConsoleProgress console(!vm["quiet"].as<bool>());
  const lr::SessionResult r = lr::RunRobotSession(c, console.Callback(), lookout::tools::InterruptStop());
  console.Finish();
  for (const auto& n : r.notes) std::cerr << "note: " << n << "\n";
  // The summary is printed on stdout, unless stdout already carries JSON (--jsonl - or
  // --summary -): then on stderr, or not again.
  if (c.summary != "-") (c.json == "-" ? std::cerr : std::cout) << r.summary_json.dump(2) << "\n";
  return 0;
}
