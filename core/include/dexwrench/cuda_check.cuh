// Launch checks for .cu files (include from .cu files only).
#pragma once

#include <cuda_runtime.h>

#include <string>

#include "dexwrench/error.h"

namespace dexwrench {

// Throws Error("WHAT: <the CUDA error>") if a kernel launch failed. Each library links its
// own static CUDA runtime, and a launch error is recorded in the runtime that launched the
// kernel, so the check must run in the same library: static, so that no library's copy
// (an unoptimized build keeps it out of line) stands in for another's.
static inline void check_launch(const char* what) {
  const cudaError_t status = cudaGetLastError();
  if (status != cudaSuccess) throw Error(std::string(what) + ": " + cudaGetErrorString(status));
}

}  // namespace dexwrench
