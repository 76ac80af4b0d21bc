// `lookout version`: the program and library versions it was built with.
#include <opencv2/core/version.hpp>

#include <boost/version.hpp>
#include <iostream>

#include "common/version.h"
#include "hogcore/simd_target.h"
#include "tools/command.h"

LOOKOUT_COMMAND(Version, "version", "print the program's and its libraries' versions") {
  namespace po = lookout::tools::po;
  po::options_description opts("options");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "version", opts, vm)) return 0;
  namespace hog = lookout::hog;
  std::cout << lookout::kProgramVersion << "\nOpenCV " << CV_VERSION << "\nBoost " << BOOST_LIB_VERSION
            << "\nSIMD target " << hog::SimdTargetName(hog::ActiveSimdTarget()) << " (supported:";
  for (hog::SimdTarget t : hog::SupportedSimdTargets()) std::cout << ' ' << hog::SimdTargetName(t);
  std::cout << "; LOOKOUT_SIMD to force)\nCPU " << hog::CpuModelName() << " (" << hog::CpuSimdFeatures()
            << ")\n";
  return 0;
}
