#include "npy_read.h"

#include "dexwrench/io.h"

namespace dexwrench::viewer {

NpyArray read_npy(const std::string& path) {
  NpyArray array;
  array.values = dexwrench::read_npy(path, &array.shape);
  return array;
}

}  // namespace dexwrench::viewer
