// The CUDA twin of Kinematics (kinematics.h): forward kinematics, its adjoint and the
// retraction for N poses on the device, one thread per pose, in float32. It runs the
// same per-pose code as the CPU (kinematics_loops.h). Every call only queues work on
// `stream` (it may be captured in a CUDA graph); `reserve` allocates.
//
//   CudaKinematics kinematics(cpu_kinematics, fingers);
//   kinematics.reserve(N);
//   kinematics.forward(q, N, /*for_gradient=*/true, stream);  // spheres(), contacts()
//   kinematics.backward(d_spheres, d_contacts, grad, N, stream);
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "dexwrench/kinematics.h"

namespace dexwrench {

class CudaKinematics {
 public:
  // Uploads the hand's tables (throws Error without a CUDA device).
  CudaKinematics(const Kinematics& kinematics, const std::vector<int>& fingers);
  ~CudaKinematics();
  CudaKinematics(const CudaKinematics&) = delete;
  CudaKinematics& operator=(const CudaKinematics&) = delete;

  // Buffers for up to `rows` poses.
  void reserve(std::int64_t rows);

  int link_count() const { return links_; }
  int sphere_count() const { return spheres_; }
  int contact_count() const { return contacts_; }

  // Sphere centres [N][S][3] and contact points [N][m][3] of q [N][D]; with `for_gradient`
  // also the link poses that `backward` needs (kept in [12 L][N], pose fastest).
  void forward(const float* q, std::int64_t N, bool for_gradient, void* stream);
  // grad [N][T] (overwritten) at the poses of the last forward, which was for the gradient of
  // the same N rows; d_* may be null (zero).
  void backward(const float* d_spheres, const float* d_contacts, float* grad, std::int64_t N,
                void* stream);
  // out [N][D] = q ⊕ delta (delta [N][T]); joints clamped to their limits.
  void retract(const float* q, const float* delta, float* out, std::int64_t N, void* stream) const;

  const float* spheres() const;
  const float* contacts() const;
  const float* sphere_radii() const;  // [S]

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  int links_ = 0, spheres_ = 0, contacts_ = 0;
  std::int64_t forward_rows_ = 0;  // rows of the last forward for the gradient (0: none)
};

}  // namespace dexwrench
