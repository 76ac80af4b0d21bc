#include "common/shortest_number.h"

#include <charconv>

namespace lookout {
namespace {
template <typename T>
std::string Shortest(T v) {
  char buf[64];  // enough for any double in its shortest form (at most 24 characters)
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace

std::string ShortestText(double v) { return Shortest(v); }
std::string ShortestText(float v) { return Shortest(v); }

}  // namespace lookout
