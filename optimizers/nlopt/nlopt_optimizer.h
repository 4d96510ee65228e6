// optimizer.nlopt: an NLopt local optimizer for each pose of the batch. NLopt works in
// R^T, so each pose is optimized over a tangent offset x around a base point,
// q = q0 ⊕ x, and the chart is re-centred (q0 <- the best pose so far, x <- 0) when a
// gradient-based run moves the rotation further than `chart_radius` (see README).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/optimizer.h"

namespace dexwrench {

struct NloptOptions {
  std::string algorithm = "LD_LBFGS";  // LD_LBFGS, LD_MMA, LD_SLSQP, LN_BOBYQA, LN_NELDERMEAD, LN_COBYLA
  std::int64_t max_evaluations = 1000;  // per pose, over all re-centrings
  double ftol_rel = 1e-8;               // stop when the relative cost change is below this
  double xtol_abs = 1e-8;               // stop when every tangent coordinate moves less than this
  // Initial step per tangent kind (derivative-free methods, MMA): metres, radians.
  double step_translation = 0.01, step_rotation = 0.1, step_joints = 0.1, step_other = 0.1;
  double chart_radius = 0.5;            // radians of rotation before re-centring (LD_ methods)
  std::int64_t vector_storage = 0;      // L-BFGS memory (0: NLopt's choice)
};

class NloptOptimizer final : public Optimizer {
 public:
  static std::vector<ConfigKey> keys();
  explicit NloptOptimizer(const Config& config);
  explicit NloptOptimizer(NloptOptions options) : options_(std::move(options)) {}

  OptimizerReport minimize(BatchProblem& problem, double* q,
                           const ProgressCallback& on_progress) const override;

  const NloptOptions& options() const { return options_; }

 private:
  NloptOptions options_;
};

}  // namespace dexwrench
