// energy.distance: the per-pose cost and its partial derivatives, shared by the CPU loop
// (distance_energy.cc, double) and the CUDA kernel (distance_cuda.cu, float), plus the
// CUDA launcher's interface. Host-compilable: no CUDA syntax here.
#pragma once

#include <cstdint>

#include "dexwrench/math.h"

namespace dexwrench::distance {

template <class T>
struct Params {
  bool to_sphere_surface = true;  // "sphere": (d - r - gap)^2; "center": |x - p|^2
  T gap = T(0);
  const T* radii = nullptr;       // [m] contact sphere radii of the task fingers
};

// ptr + offset, or null for a null buffer (a pose's rows of an optional buffer).
template <class P>
DW_HD P* rows_of(P* ptr, std::int64_t offset) {
  return ptr ? ptr + offset : nullptr;
}

// Cost of one pose of m contacts: x, p [m][3], d [m] (this pose's rows). Adds dE/dd
// ("sphere") or dE/dx and dE/dp ("center") into gd / gx, gp where those are non-null.
template <class T>
DW_HD T pose_cost(const Params<T>& k, int m, const T* x, const T* p, const T* d, T* gx, T* gp,
                  T* gd) {
  T e = T(0);
  for (int i = 0; i < m; ++i) {
    if (k.to_sphere_surface) {
      const T r = d[i] - k.radii[i] - k.gap;
      e += r * r;
      if (gd) gd[i] += T(2) * r;
    } else {
      for (int j = 0; j < 3; ++j) {
        const T r = x[3 * i + j] - p[3 * i + j];
        e += r * r;
        if (gx) gx[3 * i + j] += T(2) * r;
        if (gp) gp[3 * i + j] -= T(2) * r;
      }
    }
  }
  return e;
}

// One evaluation on the device (every pointer a device pointer; layouts as DevicePoseBatch).
struct CudaArgs {
  Params<float> params;          // params.radii on the device
  std::int64_t batch = 0;        // B
  int m = 0;
  const float* x = nullptr;      // [B][m][3] contact points
  const float* p = nullptr;      // [B][m][3] surface points
  const float* d = nullptr;      // [B][m]    signed distances
  float* cost = nullptr;         // [B], overwritten
  float* gx = nullptr;           // [B][m][3] or null: dE/dx added
  float* gp = nullptr;           // [B][m][3] or null: dE/dp added
  float* gd = nullptr;           // [B][m]    or null: dE/dd added
};

// Queues the kernel (one thread per pose) on `stream` (a cudaStream_t); throws Error if
// the launch fails or the build has no CUDA (distance_cuda.cu).
void launch_cuda(const CudaArgs& args, void* stream);

}  // namespace dexwrench::distance
