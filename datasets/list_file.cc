#include "datasets/list_file.h"

#include <fstream>
#include <stdexcept>

namespace lookout::datasets {

std::vector<ListEntry> ReadListFile(const std::filesystem::path& list,
                                    const std::filesystem::path& root) {
  std::ifstream in(list);
  if (!in) throw std::runtime_error(list.string() + ": cannot open list file");
  std::vector<ListEntry> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    const auto e = line.find_last_not_of(" \t\r");
    const std::string rel = line.substr(b, e - b + 1);
    if (rel.find('\0') != std::string::npos)
      throw std::runtime_error(list.string() + ":" + std::to_string(n) + ": NUL in path");
    const std::filesystem::path p(rel);
    out.push_back({p.is_absolute() ? p : root / p, n});
  }
  if (in.bad()) throw std::runtime_error(list.string() + ": read error");
  return out;
}

}  // namespace lookout::datasets
