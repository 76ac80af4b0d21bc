// The `lookout` program's subcommands. Each tools/<name>_command.cc registers one with
// LOOKOUT_COMMAND; main.cc dispatches on argv[1]. A command fills its library's options
// struct from Boost.ProgramOptions, calls the library and prints; nothing else.
//
// Exit status contract: 0 success; 2 usage error (unknown option, bad value, missing
// argument: throw UsageError or let Boost throw); 1 any other failure (throw).
#pragma once

#include <boost/program_options.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace lookout::tools {

namespace po = boost::program_options;

using CommandFn = int (*)(int argc, char** argv);

struct Command {
  std::string name;
  std::string summary;
  CommandFn run;
};

void RegisterCommand(Command command);
const std::vector<Command>& Commands();  // sorted by name

struct CommandRegistrar {
  CommandRegistrar(const char* name, const char* summary, CommandFn run) {
    RegisterCommand({name, summary, run});
  }
};

// A mistake in how the program was called: exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses argv (argv[0] is the subcommand name) against `options` (plus --help, added
// here). Returns false when --help was asked for and printed; the command then returns 0.
// Unknown options, bad values and missing required options throw (exit status 2).
bool ParseCommandLine(int argc, char** argv, const std::string& usage,
                      po::options_description& options, po::variables_map& vm,
                      const po::positional_options_description* positional = nullptr);

// Throws UsageError unless exactly one (or, with allow_none, at most one) of `names` is set.
void RequireOneOf(const po::variables_map& vm, const std::vector<std::string>& names,
                  bool allow_none = false);

}  // namespace lookout::tools

#define LOOKOUT_COMMAND(ident, name, summary)                                     \
  static int ident##Run(int argc, char** argv);                                   \
  static const ::lookout::tools::CommandRegistrar ident##Registrar(name, summary, \
                                                                   &ident##Run);  \
  static int ident##Run(int argc, char** argv)
