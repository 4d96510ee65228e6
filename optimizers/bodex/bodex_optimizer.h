// optimizer.bodex: BODex's optimizer (cuRobo's NewtonOptBase as BODex configures it,
// gradient_grasp_fc.yml): the gradient normalized per tangent group, momentum, one step
// size per group kind, the steps decayed every so many iterations, the last iterate kept.
//
//   d      = -(grad normalized to unit length in each group)
//   buffer = (momentum * buffer + d) / 2          (cuRobo's exact update, momentum 0.9)
//   q      = retract(q, scale * step ⊙ buffer),   scale = decay^floor(k / decay_every)
//
// One evaluation (cost and gradient) per iteration; no line search (BODex's greedy search
// over its single scale 0.1 takes the step).
#pragma once

#include <cstdint>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/optimizer.h"

namespace dexwrench {

struct BodexOptions {
  std::int64_t iterations = 500;  // evaluations, as BODex's n_iters (the first at the start)
  double step_translation = 1e-3, step_rotation = 1e-2, step_joints = 1e-2, step_other = 1e-2;
  double momentum = 0.9;
  bool normalize = true;
  double decay = 0.95;
  std::int64_t decay_every = 50;
  bool cuda_graph = true;
};

// Base step of each tangent coordinate [T], from its group's kind.
std::vector<double> bodex_base_steps(const std::vector<TangentGroup>& groups, const BodexOptions& o);

// The CUDA twin (bodex_optimizer_cuda.cu).
OptimizerReport minimize_bodex_cuda(const BodexOptions& options, const std::vector<double>& base_steps,
                                    const std::vector<TangentGroup>& groups, DeviceBatchProblem& problem, float* q,
                                    const ProgressCallback& on_progress);

class BodexOptimizer final : public Optimizer {
 public:
  static std::vector<ConfigKey> keys();
  explicit BodexOptimizer(const Config& config);
  explicit BodexOptimizer(BodexOptions options) : options_(options) {}

  OptimizerReport minimize(BatchProblem& problem, double* q, const ProgressCallback& on_progress) const override;
  bool has_cuda() const override;
  OptimizerReport minimize_cuda(DeviceBatchProblem& problem, float* q, const ProgressCallback& on_progress) const override;

 private:
  BodexOptions options_;
};

}  // namespace dexwrench
