// Atomic file replacement: a reader sees the old file or the whole new one, never a
// part. Used for models, checkpoints and every result file the tools write.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string_view>

namespace lookout {

// Writes `bytes` to `path` through a temporary file in the same folder: the temporary is
// written and fsync'ed, renamed over `path`, and the folder is fsync'ed, so after a return
// the new file survives a power cut, and a process killed at any point leaves `path`
// either old or new, whole (a killed writer may leave its hidden temporary
// ".<name>.tmp<N>" behind; it is never read). Creates missing parent folders. Throws
// std::runtime_error naming the file on any failure; `path` is then untouched.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// Same, with the content produced by `write` into a binary stream. If `write` throws,
// the temporary file is removed and the exception propagates.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write);

// Reads a whole file; throws std::runtime_error naming the file when it cannot.
std::string ReadFile(const std::filesystem::path& path);

}  // namespace lookout
