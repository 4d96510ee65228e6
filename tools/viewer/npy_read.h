// Reading NumPy .npy arrays (what `job.synthesis` and the evaluator write) into doubles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dexwrench::viewer {

struct NpyArray {
  std::vector<std::int64_t> shape;
  std::vector<double> values;  // C order
  std::int64_t size() const { return static_cast<std::int64_t>(values.size()); }
};

// Reads a version 1/2/3 .npy file in C order whose dtype is little-endian float (f4, f8),
// signed or unsigned integer (1, 2, 4, 8 bytes) or bool. Throws Error naming the file and
// what is wrong (missing, not .npy, Fortran order, unsupported dtype, truncated).
NpyArray read_npy(const std::string& path);

}  // namespace dexwrench::viewer
