// lookout: the command-line program. Dispatches `lookout <command> ...` to the
// registered subcommands ("bench <name>" commands are registered as "bench <name>") and maps failures to exit statuses (see tools/command.h).
#include <opencv2/core/utils/logger.hpp>

#include <boost/program_options/errors.hpp>

#include <cstring>
#include <exception>
#include <iostream>

#include "common/version.h"
#include "tools/command.h"

namespace {

void PrintUsage(std::ostream& out) {
  out << "usage: lookout <command> [options]    (lookout <command> --help for its options)\n\n"
         "commands:\n";
  for (const auto& c : lookout::tools::Commands())
    out << "  " << c.name << std::string(c.name.size() < 14 ? 14 - c.name.size() : 1, ' ')
        << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  using lookout::tools::Commands;
  // Our own messages name the file and what is wrong; OpenCV's warnings would repeat them.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  if (argc < 2) {
    PrintUsage(std::cerr);
    return 2;
  }
  std::string name = argv[1];
  // Two-word commands ("bench hog"): argv[2] names the member of the group.
  const bool group = name == "bench";
  if (group) {
    // `bench --help` lists the commands; no target, or any other option in its place
    // (`bench --anything`), is a usage error.
    if (argc >= 3 && (std::strcmp(argv[2], "--help") == 0 || std::strcmp(argv[2], "-h") == 0)) {
      PrintUsage(std::cout);
      return 0;
    }
    if (argc < 3 || argv[2][0] == '-') {
      if (argc >= 3) std::cerr << "lookout bench: '" << argv[2] << "' is not a bench target\n\n";
      PrintUsage(std::cerr);
      return 2;
    }
    name += std::string(" ") + argv[2];
    ++argv;
    --argc;
  }
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(std::cout);
    return 0;
  }
  if (name == "--version") {
    std::cout << lookout::kProgramVersion << "\n";
    return 0;
  }
  for (const auto& c : Commands()) {
    if (c.name != name) continue;
    try {
      return c.run(argc - 1, argv + 1);
    } catch (const lookout::tools::UsageError& e) {
      std::cerr << "lookout " << name << ": " << e.what() << "\n(see lookout " << name
                << " --help)\n";
      return 2;
    } catch (const boost::program_options::error& e) {
      std::cerr << "lookout " << name << ": " << e.what() << "\n(see lookout " << name
                << " --help)\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "lookout " << name << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "lookout: unknown command '" << name << "'\n\n";
  PrintUsage(std::cerr);
  return 2;
}
