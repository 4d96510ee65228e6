// energy.penetration: the per-pose cost and its partial derivatives, shared by the CPU
// loop (penetration_energy.cc, double) and the CUDA kernel (penetration_cuda.cu, float),
// plus the CUDA launcher's interface. Host-compilable: no CUDA syntax here.
#pragma once

#include <cstdint>

#include "dexwrench/math.h"

namespace dexwrench::penetration {

// sum_s max(0, r_s + margin - d_s) of one pose: radii [S], d [S] (this pose's signed
// distances); adds dE/dd (-1 for every sphere that reaches in) into gd when non-null.
template <class T>
DW_HD T pose_cost(int S, T margin, const T* radii, const T* d, T* gd) {
  T e = T(0);
  for (int s = 0; s < S; ++s) {
    const T depth = radii[s] + margin - d[s];
    if (depth <= T(0)) continue;
    e += depth;
    if (gd) gd[s] -= T(1);
  }
  return e;
}

// One evaluation on the device (device pointers; layouts as DevicePoseBatch).
struct CudaArgs {
  std::int64_t batch = 0;     // B
  int spheres = 0;            // S
  float margin = 0;
  const float* radii = nullptr;     // [S]
  const float* distance = nullptr;  // [B][S] signed distances of the centres
  float* cost = nullptr;            // [B], overwritten
  float* gd = nullptr;              // [B][S] or null: dE/dd added
};

// Queues the kernel (one thread per pose) on `stream` (a cudaStream_t); throws Error if
// the launch fails or the build has no CUDA (penetration_cuda.cu).
void launch_cuda(const CudaArgs& args, void* stream);

}  // namespace dexwrench::penetration
