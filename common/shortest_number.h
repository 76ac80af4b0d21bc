// The shortest decimal text that reads back (std::from_chars / strtod) as the same value:
// what the project's text files (.lkleg, robot.yml, ...) write, so that a model or a
// configuration written and read again is bit-identical, without 17 digits on every 0.1.
#pragma once

#include <string>

namespace lookout {

std::string ShortestText(double v);
std::string ShortestText(float v);  // shortest as a float: 0.1f writes "0.1"

}  // namespace lookout
