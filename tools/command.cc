#include "tools/command.h"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <optional>

namespace lookout::tools {
namespace {
std::vector<Command>& Registry() {
  static std::vector<Command> commands;
  return commands;
}

// The switch pairs AddSwitch declared in `options`: the names X with a "no-X" beside them.
bool IsSwitch(const po::options_description& options, const std::string& name) {
  const auto* on = options.find_nothrow(name, false);
  const auto* off = options.find_nothrow("no-" + name, false);
  return on && off && on->semantic()->max_tokens() == 0 && off->semantic()->max_tokens() == 0;
}

// "1", "true", "yes", "on" -> 1; "0", "false", "no", "off" -> 0; anything else -> -1.
int BoolWord(std::string v) {
  std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return std::tolower(c); });
  if (v == "1" || v == "true" || v == "yes" || v == "on") return 1;
  if (v == "0" || v == "false" || v == "no" || v == "off") return 0;
  return -1;
}

void Deprecation(const std::string& command, const std::string& what, const std::string& use) {
  std::cerr << "lookout " << command << ": " << what << " is deprecated and goes in the next release; use "
            << use << "\n";
}

// Rewrites the spellings of one release ago into this dialect's, saying so on stderr.
std::vector<std::string> Rewrite(const std::string& command, std::vector<std::string> in,
                                 const po::options_description& options,
                                 const std::vector<DeprecatedFlag>& deprecated) {
  std::vector<std::string> out;
  for (size_t i = 0; i < in.size(); ++i) {
    const std::string& a = in[i];
    if (a.rfind("--", 0) != 0 || a.size() < 3) {
      out.push_back(a);
      continue;
    }
    const size_t eq = a.find('=');
    std::string name = a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
    std::optional<std::string> inline_value;
    if (eq != std::string::npos) inline_value = a.substr(eq + 1);
    const auto old = std::find_if(deprecated.begin(), deprecated.end(),
                                  [&](const DeprecatedFlag& d) { return d.old_name == name; });
    if (old != deprecated.end()) {
      Deprecation(command, "--" + name + (old->note.empty() ? "" : " (" + old->note + ")"),
                  "--" + old->new_name);
      name = old->new_name;
      if (!IsSwitch(options, name)) {
        std::string v;
        if (inline_value) v = *inline_value;
        else if (i + 1 < in.size()) v = in[++i];
        else throw UsageError("--" + old->old_name + " needs a value");
        out.push_back("--" + name);
        out.push_back(old->convert ? old->convert(v) : v);
        continue;
      }
    }
    if (IsSwitch(options, name)) {
      // The value forms of a boolean: --name 1, --name=false.
      int b = -1;
      if (inline_value) {
        b = BoolWord(*inline_value);
        if (b < 0) throw UsageError("--" + name + " is a switch (or --no-" + name + "), not '" + *inline_value + "'");
      } else if (i + 1 < in.size() && BoolWord(in[i + 1]) >= 0) {
        b = BoolWord(in[++i]);
      }
      if (b >= 0) {
        Deprecation(command, "--" + name + " " + (inline_value ? *inline_value : in[i]),
                    b ? "--" + name : "--no-" + name);
        out.push_back(b ? "--" + name : "--no-" + name);
      } else {
        out.push_back("--" + name);
      }
      continue;
    }
    if (inline_value) out.push_back("--" + name + "=" + *inline_value);
    else out.push_back("--" + name);
  }
  return out;
}

}  // namespace

void RegisterCommand(Command command) {
  auto& r = Registry();
  r.push_back(std::move(command));
  std::sort(r.begin(), r.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
}

const std::vector<Command>& Commands() { return Registry(); }

void AddSwitch(po::options_description& options, const std::string& name,
               const std::string& help, bool* value) {
  std::string on_help = help;
  if (value) on_help += *value ? " (default: on)" : " (default: off)";
  auto on = po::bool_switch();
  auto off = po::bool_switch();
  if (value) {
    on->notifier([value](bool given) { if (given) *value = true; });
    off->notifier([value](bool given) { if (given) *value = false; });
  }
  options.add_options()(name.c_str(), on, on_help.c_str())(
      ("no-" + name).c_str(), off, ("the opposite of --" + name).c_str());
}

bool ParseCommandLine(int argc, char** argv, const std::string& usage,
                      po::options_description& options, po::variables_map& vm,
                      const po::positional_options_description* positional,
                      const std::vector<DeprecatedFlag>& deprecated) {
  options.add_options()("help,h", "show this help and exit");
  const std::string command = argc > 0 ? argv[0] : "";
  // argv[0] (the subcommand) is not an argument, as a program name would not be.
  const std::vector<std::string> args =
      Rewrite(command, std::vector<std::string>(argv + std::min(argc, 1), argv + argc), options, deprecated);
  auto parser = po::command_line_parser(args).options(options);
  if (positional) parser.positional(*positional);
  else parser.positional(po::positional_options_description());  // no stray arguments
  po::store(parser.run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: lookout " << usage << "\n\n" << options << "\n";
    if (!deprecated.empty()) {
      std::cout << "old spellings, read for one release (with a line on stderr):\n";
      for (const auto& d : deprecated)
        std::cout << "  --" << d.old_name << " -> --" << d.new_name
                  << (d.note.empty() ? "" : "  (" + d.note + ")") << "\n";
    }
    return false;
  }
  for (const auto& o : options.options()) {
    const std::string& n = o->long_name();
    if (n.rfind("no-", 0) == 0 && IsSwitch(options, n.substr(3)) && vm[n].as<bool>() &&
        vm[n.substr(3)].as<bool>())
      throw UsageError("give only one of --" + n.substr(3) + ", --" + n);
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

std::unique_ptr<tbb::global_control> LimitThreads(int threads) {
  if (threads < 0) throw UsageError("--threads must be >= 0");
  if (threads == 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               size_t(threads));
}

}  // namespace lookout::tools
