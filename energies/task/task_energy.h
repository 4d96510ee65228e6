// energy.task_cosine and energy.task_l2: the task-oriented energy (paper Eq. 9) and its
// L2 variant (Ablation 1), batched over poses, on the CPU and on the GPU.
#pragma once

#include <vector>

#include "dexwrench/energy.h"

namespace dexwrench {

class TaskEnergy final : public Energy {
 public:
  double sphere_distance_horizon() const override { return 0; }  // reads no sphere distance
  explicit TaskEnergy(TaskDistance distance) : distance_(distance) {}
  void prepare(const SynthesisSetup& setup) override;
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override;
  // Uploads u and the targets, allocates the scratch of up to max_batch poses.
  bool prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) override;
  // normalize -> contact model's support_cuda -> cost (and dE/dw) -> support_vjp_cuda -> VJP.
  void evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                     void* stream) const override;

 private:
  const char* name() const;

  TaskDistance distance_;
  const ContactModel* model_ = nullptr;
  Friction friction_;
  bool normalize_ = true;
  std::int64_t K_ = 0;
  int m_ = 0;                    // contacts of the run
  std::vector<double> u_;        // [6][K]
  std::vector<double> targets_;  // [6][K] s_Wt(u_k)

  // The device side (prepare_cuda); scratch for up to max_batch_ poses.
  std::int64_t max_batch_ = 0;
  DeviceArray<float> u_device_, targets_device_;  // [6][K]
  mutable DeviceArray<float> p_device_;           // [B][m][3] normalized p
  mutable DeviceArray<float> w_device_;           // [B][6][K]
  mutable DeviceArray<float> gw_device_;          // [B][6][K]
  mutable DeviceArray<float> gp_device_;          // [B][m][3] dE/dp'
  mutable DeviceArray<float> gn_device_;          // [B][m][3] dE/dn
};

}  // namespace dexwrench
