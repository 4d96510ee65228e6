// energy.task_cosine and energy.task_l2: the task-oriented energy (paper Eq. 9) and its
// L2 variant (Ablation 1), batched over poses.
#pragma once

#include <vector>

#include "dexwrench/energy.h"

namespace dexwrench {

class TaskEnergy final : public Energy {
 public:
  explicit TaskEnergy(TaskDistance distance) : distance_(distance) {}
  void prepare(const SynthesisSetup& setup) override;
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override;

 private:
  TaskDistance distance_;
  const ContactModel* model_ = nullptr;
  Friction friction_;
  bool normalize_ = true;
  std::int64_t K_ = 0;
  std::vector<double> u_;        // [6][K]
  std::vector<double> targets_;  // [6][K] s_Wt(u_k)
};

}  // namespace dexwrench
