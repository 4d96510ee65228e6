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

// dexwrench::read_npy (dexwrench/io.h) with its shape, for the page builders.
NpyArray read_npy(const std::string& path);

}  // namespace dexwrench::viewer
