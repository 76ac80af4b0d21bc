#include "common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace lookout {
namespace {

std::runtime_error FileError(const std::filesystem::path& path, const std::string& what) {
  return std::runtime_error(path.string() + ": " + what);
}

// fsync through a descriptor: std::ofstream cannot, and a rename of unflushed data can
// leave an empty file after a power cut.
void SyncFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw FileError(path, "cannot reopen to sync");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw FileError(path, "fsync failed");
}

// fsync of the folder after the rename: the rename lives in the folder's entry, and until
// the folder is on disk a power cut can bring back the old entry or, on some file systems,
// neither the old file nor the new one (the temporary is then all that is left).
void SyncFolder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) throw FileError(folder, "cannot open folder to sync");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw FileError(folder, "fsync of the folder failed");
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write) {
  const auto parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw FileError(parent, "cannot create folder: " + ec.message());
  std::random_device rd;
  const auto tmp = parent / ("." + path.filename().string() + ".tmp" + std::to_string(rd()));
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw FileError(tmp, "cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw FileError(path, "write failed (disk full?)");
    }
    SyncFile(tmp);
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw FileError(path, "cannot replace: " + ec.message());
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  // After the rename the new file is in place; only its durability is left.
  SyncFolder(parent);
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw FileError(path, "read failed");
  return ss.str();
}

}  // namespace lookout
