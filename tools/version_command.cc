// `lookout version`: the program and library versions it was built with.
#include <opencv2/core/version.hpp>

#include <boost/version.hpp>
#include <iostream>

#include "common/version.h"
#include "tools/command.h"

LOOKOUT_COMMAND(Version, "version", "print the program's and its libraries' versions") {
  namespace po = lookout::tools::po;
  po::options_description opts("options");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "version", opts, vm)) return 0;
  std::cout << lookout::kProgramVersion << "\nOpenCV " << CV_VERSION << "\nBoost " << BOOST_LIB_VERSION << "\n";
  return 0;
}
