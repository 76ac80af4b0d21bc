// List files as in ../shared/datasets: one path per line, relative to a root folder.
// Blank lines and lines starting with '#' are ignored; surrounding whitespace is trimmed.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lookout::datasets {

struct ListEntry {
  std::filesystem::path path;  // root / the line
  int line = 0;                // 1-based line number in the list file
};

// Absolute paths are used as they are. Throws std::runtime_error naming the list file
// when it cannot be read, and file:line for a line that cannot be a path.
std::vector<ListEntry> ReadListFile(const std::filesystem::path& list,
                                    const std::filesystem::path& root);

}  // namespace lookout::datasets
