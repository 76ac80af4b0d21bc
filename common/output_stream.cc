#include "common/output_stream.h"

#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <utility>

#include "common/atomic_file.h"

namespace lookout {

LineWriter::LineWriter(const std::filesystem::path& path) : name_(path.string()) {
  if (IsStandardOutput(path)) {
    std::cout.flush();  // what the program printed before comes first
    file_ = stdout;
    return;
  }
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error(name_ + ": cannot write (" + std::strerror(errno) + ")");
  owned_ = true;
}

LineWriter::~LineWriter() {
  if (owned_ && file_) std::fclose(file_);
}

LineWriter::LineWriter(LineWriter&& other) noexcept
    : name_(std::move(other.name_)), file_(std::exchange(other.file_, nullptr)),
      owned_(std::exchange(other.owned_, false)), lines_(other.lines_) {}

LineWriter& LineWriter::operator=(LineWriter&& other) noexcept {
  if (this != &other) {
    if (owned_ && file_) std::fclose(file_);
    name_ = std::move(other.name_);
    file_ = std::exchange(other.file_, nullptr);
    owned_ = std::exchange(other.owned_, false);
    lines_ = other.lines_;
  }
  return *this;
}

void LineWriter::Write(std::string_view line) {
  if (!file_) return;
  buffer_.assign(line);
  buffer_ += '\n';
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() || std::fflush(file_) != 0)
    throw std::runtime_error(name_ + ": write failed (" + std::strerror(errno) + ")");
  ++lines_;
}

void WriteOutput(const std::filesystem::path& path, std::string_view text) {
  if (IsStandardOutput(path)) {
    std::cout << text;
    std::cout.flush();
    return;
  }
  WriteFileAtomically(path, text);
}

}  // namespace lookout
