// Output files: written to a temporary name and renamed, so an interrupted run
// never leaves a torn file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dexwrench {

// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomic(const std::string& path, const std::string& bytes);

// A NumPy .npy file (little-endian, C order) of float32 or float64 with `shape`.
void write_npy(const std::string& path, const std::vector<float>& data,
               const std::vector<std::int64_t>& shape);
void write_npy(const std::string& path, const std::vector<double>& data,
               const std::vector<std::int64_t>& shape);

// Reads a .npy file (versions 1-3, C order; little-endian float, signed or unsigned
// integers, bool) as doubles; `shape` receives its dimensions. Throws Error naming the
// file and what is wrong (missing, not .npy, Fortran order, unsupported dtype, truncated).
std::vector<double> read_npy(const std::string& path, std::vector<std::int64_t>* shape = nullptr);

// Creates a folder and its parents; throws Error naming it on failure.
void make_dirs(const std::string& path);

}  // namespace dexwrench
