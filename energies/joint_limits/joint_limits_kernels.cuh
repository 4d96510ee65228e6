// energy.joint_limits: the per-pose cost and its partial derivatives, shared by the CPU
// loop (joint_limits_energy.cc, double) and the CUDA kernel (joint_limits_cuda.cu, float),
// plus the CUDA launcher's interface. Host-compilable: no CUDA syntax here.
#pragma once

#include <cstdint>

#include "dexwrench/math.h"

namespace dexwrench::joint_limits {

// sum_j max(0, lower_j + margin - q_j)^2 + max(0, q_j - upper_j + margin)^2 of one pose:
// q [7 + n] (root, then the n joints), lower, upper [n]. Adds dE/dq_j into the joint
// entries g[6 + j] of the pose's tangent row g [6 + n] when g is non-null.
template <class T>
DW_HD T pose_cost(int n, T margin, const T* lower, const T* upper, const T* q, T* g) {
  T e = T(0);
  for (int j = 0; j < n; ++j) {
    const T qj = q[7 + j];
    const T below = lower[j] + margin - qj, above = qj - upper[j] + margin;
    T gj = T(0);
    if (below > T(0)) {
      e += below * below;
      gj -= T(2) * below;
    }
    if (above > T(0)) {
      e += above * above;
      gj += T(2) * above;
    }
    if (g) g[6 + j] += gj;
  }
  return e;
}

// One evaluation on the device (device pointers; layouts as DevicePoseBatch).
struct CudaArgs {
  std::int64_t batch = 0;  // B
  int joints = 0;          // n; q rows have 7 + n entries
  int tangent = 0;         // T: tangent rows have T entries (>= 6 + n)
  float margin = 0;
  const float* lower = nullptr;  // [n]
  const float* upper = nullptr;  // [n]
  const float* q = nullptr;      // [B][7 + n]
  float* cost = nullptr;         // [B], overwritten
  float* g = nullptr;            // [B][T] or null: dE/dq added into the joint entries
};

// Queues the kernel (one thread per pose) on `stream` (a cudaStream_t); throws Error if
// the launch fails or the build has no CUDA (joint_limits_cuda.cu).
void launch_cuda(const CudaArgs& args, void* stream);

}  // namespace dexwrench::joint_limits
