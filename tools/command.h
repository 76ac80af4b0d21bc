// The `lookout` program's subcommands. Each tools/<name>_command.cc registers one with
// LOOKOUT_COMMAND; main.cc dispatches on argv[1]. A command fills its library's options
// struct from Boost.ProgramOptions, calls the library and prints; nothing else.
//
// Exit status contract: 0 success; 2 usage error (unknown option, bad value, missing
// argument: throw UsageError or let Boost throw); 1 any other failure (throw).
#pragma once

#include <boost/program_options.hpp>
#include <tbb/global_control.h>

#include <functional>
#include <memory>
#include <sstream>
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

// The one dialect of every subcommand (README.md, "The program"):
//  - every option that is a quantity states its unit in its help: [m], [s], [ms], [Hz],
//    [deg], [m/s], [px], [steps/s], ...; angles are degrees on the command line and in
//    YAML (radians only inside the libraries);
//  - a boolean is a switch pair, `--name` and `--no-name` (AddSwitch);
//  - `--out DIR` is always a folder, `--output FILE` one file;
//  - `--json FILE` is one JSON document, `--jsonl FILE` JSON lines;
//  - `--threads N`: 0 = all cores, the default (`bench detect` compares the counts of its
//    own `--thread-counts`, docs/BENCHMARKS.md);
//  - a spelling this dialect replaced keeps working for one release (DeprecatedFlag), with
//    a deprecation line on stderr.

// An option whose default is the options struct's own value, *field (the one place it is
// written), shown in the help in its shortest form (0.04, not 0.040000000000000001).
template <typename T>
po::typed_value<T>* Defaulted(T* field) {
  std::ostringstream text;
  text << *field;
  return po::value(field)->default_value(*field, text.str());
}

// A boolean option: `--name` sets it, `--no-name` clears it; giving both is a usage error.
// With `value`, the result lands there and its current value is the default the help shows;
// without, read vm[name] / vm["no-" + name] (each true when given). The old value forms
// (`--name 1`, `--name false`, `--name=yes`) are read as the switches for one release, with
// a deprecation line on stderr.
void AddSwitch(po::options_description& options, const std::string& name,
               const std::string& help, bool* value = nullptr);

// An old spelling kept for one release: `--old_name V` is read as `--new_name convert(V)`
// (V itself without `convert`; a switch when `new_name` takes no value), after a line on
// stderr: "lookout CMD: --old_name is deprecated (note); use --new_name".
struct DeprecatedFlag {
  std::string old_name;
  std::string new_name;
  std::string note;
  std::function<std::string(const std::string&)> convert;
};

// Parses argv (argv[0] is the subcommand name) against `options` (plus --help, added
// here). Returns false when --help was asked for and printed; the command then returns 0.
// Unknown options, bad values and missing required options throw (exit status 2).
bool ParseCommandLine(int argc, char** argv, const std::string& usage,
                      po::options_description& options, po::variables_map& vm,
                      const po::positional_options_description* positional = nullptr,
                      const std::vector<DeprecatedFlag>& deprecated = {});

// Throws UsageError unless exactly one (or, with allow_none, at most one) of `names` is set.
void RequireOneOf(const po::variables_map& vm, const std::vector<std::string>& names,
                  bool allow_none = false);

// `--threads N` of the batch commands (eval, train-svm, train-verifier): 0 is every core (no
// limit), N > 0 caps TBB's parallelism for as long as the result lives. Throws UsageError
// for N < 0.
std::unique_ptr<tbb::global_control> LimitThreads(int threads);

}  // namespace lookout::tools

#define LOOKOUT_COMMAND(ident, name, summary)                                     \
  static int ident##Run(int argc, char** argv);                                   \
  static const ::lookout::tools::CommandRegistrar ident##Registrar(name, summary, \
                                                                   &ident##Run);  \
  static int ident##Run(int argc, char** argv)
