#include "common/npy.h"

#include <cstring>
#include <regex>
#include <stdexcept>
#include <string>

#include "common/atomic_file.h"

namespace lookout {

void WriteNpyFloat32(const std::filesystem::path& path, const std::vector<float>& data,
                     size_t rows, size_t cols) {
  if (data.size() != rows * cols)
    throw std::invalid_argument("WriteNpyFloat32: data size does not match shape");
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  // Magic (6) + version (2) + header length (2) + header, padded to 64 bytes, '\n' last.
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write("\x93NUMPY\x01\x00", 8);
    const uint16_t len = static_cast<uint16_t>(header.size());
    const char len_bytes[2] = {char(len & 0xff), char(len >> 8)};
    out.write(len_bytes, 2);
    out.write(header.data(), std::streamsize(header.size()));
    out.write(reinterpret_cast<const char*>(data.data()),
              std::streamsize(data.size() * sizeof(float)));
  });
}

NpyArray ReadNpyFloat32(const std::filesystem::path& path) {
  const std::string bytes = ReadFile(path);
  auto fail = [&](const std::string& what) {
    return std::runtime_error(path.string() + ": not a float32 .npy file: " + what);
  };
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw fail("bad magic");
  const size_t hlen = uint8_t(bytes[8]) | (size_t(uint8_t(bytes[9])) << 8);
  if (bytes.size() < 10 + hlen) throw fail("truncated header");
  const std::string header = bytes.substr(10, hlen);
  if (header.find("'<f4'") == std::string::npos) throw fail("dtype is not <f4");
  if (header.find("'fortran_order': False") == std::string::npos) throw fail("Fortran order");
  std::smatch m;
  if (!std::regex_search(header, m, std::regex(R"('shape': \(([0-9, ]*)\))")))
    throw fail("no shape");
  NpyArray a;
  size_t count = 1;
  const std::string dims = m[1];
  std::regex num("[0-9]+");
  // The element count is bounded by the bytes in the file, so every dimension and every
  // partial product is checked against that before it is used (a shape such as
  // (4611686018427387904, 4) must not wrap around to a small count).
  const size_t max_count = (bytes.size() - 10 - hlen) / 4;
  for (auto it = std::sregex_iterator(dims.begin(), dims.end(), num); it != std::sregex_iterator();
       ++it) {
    const std::string d = it->str();
    if (d.size() > 18) throw fail("shape dimension " + d + " is larger than the file");
    const size_t n = std::stoull(d);
    a.shape.push_back(n);
    if (n != 0 && count > max_count / n) throw fail("shape holds more values than the file");
    count *= n;
  }
  if (bytes.size() != 10 + hlen + count * 4) throw fail("data size does not match shape");
  a.data.resize(count);
  // memcpy with a null destination is undefined even for zero bytes (an empty array).
  if (count > 0) std::memcpy(a.data.data(), bytes.data() + 10 + hlen, count * 4);
  return a;
}

}  // namespace lookout
