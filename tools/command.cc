#include "tools/command.h"

#include <algorithm>
#include <iostream>

namespace lookout::tools {
namespace {
std::vector<Command>& Registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace

void RegisterCommand(Command command) {
  auto& r = Registry();
  r.push_back(std::move(command));
  std::sort(r.begin(), r.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
}

const std::vector<Command>& Commands() { return Registry(); }

bool ParseCommandLine(int argc, char** argv, const std::string& usage,
                      po::options_description& options, po::variables_map& vm,
                      const po::positional_options_description* positional) {
  options.add_options()("help,h", "show this help and exit");
  // argv[0] (the subcommand) is skipped by Boost, as a program name would be.
  auto parser = po::command_line_parser(argc, argv).options(options);
  if (positional) parser.positional(*positional);
  else parser.positional(po::positional_options_description());  // no stray arguments
  po::store(parser.run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: lookout " << usage << "\n\n" << options << "\n";
    return false;
  }
  po::notify(vm);
  return true;
}

void RequireOneOf(const po::variables_map& vm, const std::vector<std::string>& names,
                  bool allow_none) {
  int set = 0;
  std::string list;
  for (const auto& n : names) {
    set += vm.count(n) ? 1 : 0;
    list += (list.empty() ? "--" : ", --") + n;
  }
  if (set > 1) throw UsageError("give only one of " + list);
  if (set == 0 && !allow_none) throw UsageError("give one of " + list);
}

}  // namespace lookout::tools
