// optimizer.greedy_gd: gradient descent with greedy line search (paper Sec. IV-C).
//
// Per iteration: one batched gradient evaluation, then every step multiplier tried at
// once (one batched cost evaluation each, at q ⊕ (-step · direction)); per pose the
// best candidate is kept if it lowers the cost. Written as the CPU twin of a GPU loop:
// every stage is a loop over poses with no branching beyond "keep the best".
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/optimizer.h"

namespace dexwrench {

struct GreedyGdOptions {
  std::int64_t iterations = 500;
  // Base step per tangent kind: metres (translation), radians (rotation, joints).
  double step_translation = 1e-3, step_rotation = 1e-2, step_joints = 1e-2, step_other = 1e-2;
  std::vector<double> multipliers = {1.0, 0.5, 0.25, 0.125};  // candidates: base · multiplier
  bool normalize = true;         // unit gradient per tangent group (as BODex)
  double decay = 0.95;           // base step x decay ...
  std::int64_t decay_every = 50;  // ... every this many iterations (0: never)
  bool monotone = true;          // keep the pose when no candidate lowers its cost
  std::int64_t patience = 0;     // stop after this many iterations without improvement (0: off)
  bool cuda_graph = true;        // CUDA backend: replay one captured iteration
};

// The CUDA twin (greedy_gd_cuda.cu): base step per tangent coordinate [T] given.
OptimizerReport minimize_greedy_cuda(const GreedyGdOptions& options, const std::vector<double>& base_steps,
                                     const std::vector<TangentGroup>& groups, DeviceBatchProblem& problem,
                                     float* q, const ProgressCallback& on_progress);

class GreedyGd final : public Optimizer {
 public:
  static std::vector<ConfigKey> keys();
  explicit GreedyGd(const Config& config);
  explicit GreedyGd(GreedyGdOptions options) : options_(std::move(options)) {}

  OptimizerReport minimize(BatchProblem& problem, double* q,
                           const ProgressCallback& on_progress) const override;
  bool has_cuda() const override;
  OptimizerReport minimize_cuda(DeviceBatchProblem& problem, float* q,
                                const ProgressCallback& on_progress) const override;

  const GreedyGdOptions& options() const { return options_; }

 private:
  GreedyGdOptions options_;
};

}  // namespace dexwrench
