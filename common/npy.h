// NumPy .npy files (format version 1.0), so users can np.load() what the tools write.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

namespace lookout {

// Writes a C-order float32 array of shape (rows, cols), atomically.
// Requires data.size() == rows * cols.
void WriteNpyFloat32(const std::filesystem::path& path, const std::vector<float>& data,
                     size_t rows, size_t cols);

struct NpyArray {
  std::vector<size_t> shape;
  std::vector<float> data;
};

// Reads a little-endian float32 C-order .npy; throws naming the file and what is wrong.
NpyArray ReadNpyFloat32(const std::filesystem::path& path);

}  // namespace lookout
