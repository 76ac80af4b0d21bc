// The message of an options struct's Validate() when a field is wrong, in one form for
// every struct: "OccupancyGridOptions.resolution_m = -1: must be > 0". The field names
// the struct member; users of the command line see the same words through the tools'
// usage errors.
#pragma once

#include <sstream>
#include <stdexcept>

namespace lookout {

[[noreturn]] inline void ThrowInvalidOption(const char* options, const char* field, double value, const char* want) {
  std::ostringstream s;
  s << options << "." << field << " = " << value << ": " << want;
  throw std::invalid_argument(s.str());
}

}  // namespace lookout
