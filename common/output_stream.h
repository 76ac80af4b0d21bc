// Result outputs that a tool streams or writes once, where "-" means standard output.
//  - LineWriter: JSON lines (or any lines) written and flushed one at a time, so that a
//    run that is interrupted (SIGINT/SIGTERM, a crash after the line) keeps every line
//    it wrote, each whole. The file is written in place (not atomically: it grows while
//    the run goes on); it is created (truncated) when the writer opens.
//  - WriteOutput: one document, through WriteFileAtomically, or on standard output.
//
// Thread safety: one writer per thread; standard output is shared with the process.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace lookout {

// True for the name that means standard output ("-").
inline bool IsStandardOutput(const std::filesystem::path& path) { return path == "-"; }

class LineWriter {
 public:
  LineWriter() = default;  // closed: Write does nothing
  // Opens `path` ("-": standard output). Throws std::runtime_error naming the file when it
  // cannot be created; creates missing parent folders.
  explicit LineWriter(const std::filesystem::path& path);
  ~LineWriter();
  LineWriter(LineWriter&& other) noexcept;
  LineWriter& operator=(LineWriter&& other) noexcept;
  LineWriter(const LineWriter&) = delete;
  LineWriter& operator=(const LineWriter&) = delete;

  bool is_open() const { return file_ != nullptr; }
  // Writes `line` and a newline in one write and flushes them to the operating system.
  // Throws std::runtime_error naming the file when the write fails (a full disk).
  void Write(std::string_view line);
  int64_t lines() const { return lines_; }

 private:
  std::string name_;
  std::FILE* file_ = nullptr;
  bool owned_ = false;
  std::string buffer_;
  int64_t lines_ = 0;
};

// Writes `text` to `path` with WriteFileAtomically, or to standard output (flushed) when
// `path` is "-". Throws what WriteFileAtomically throws.
void WriteOutput(const std::filesystem::path& path, std::string_view text);

}  // namespace lookout
