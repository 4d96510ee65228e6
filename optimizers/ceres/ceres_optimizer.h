// optimizer.ceres: Ceres' GradientProblemSolver (line search: L-BFGS, BFGS, nonlinear
// conjugate gradients or steepest descent) for each pose of the batch, the pose
// manifold given to Ceres as a ceres::Manifold whose Plus is the problem's retract.
// Ceres headers stay in ceres_optimizer.cc.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/optimizer.h"

namespace dexwrench {

struct CeresOptions {
  std::int64_t iterations = 500;         // per pose, over all restarts
  std::string direction = "lbfgs";       // lbfgs, bfgs, nonlinear_conjugate_gradient, steepest_descent
  std::int64_t lbfgs_rank = 20;          // L-BFGS memory
  std::string line_search = "wolfe";     // wolfe, armijo (Ceres: (L)BFGS need wolfe)
  double function_tolerance = 1e-6;      // stop when |df| / f < this
  double gradient_tolerance = 1e-10;     // stop when max |x - (x ⊕ -g)| < this
  double parameter_tolerance = 1e-8;     // stop when |step| / (|x| + tol) < this
  std::int64_t max_restarts = 10;        // fresh solves while a solve still lowers the cost
};

class CeresOptimizer final : public Optimizer {
 public:
  static std::vector<ConfigKey> keys();
  // Throws Error for combinations Ceres refuses (naming `where`).
  explicit CeresOptimizer(const Config& config);
  CeresOptimizer(CeresOptions options, const std::string& where);

  OptimizerReport minimize(BatchProblem& problem, double* q,
                           const ProgressCallback& on_progress) const override;

  const CeresOptions& options() const { return options_; }

 private:
  CeresOptions options_;
};

}  // namespace dexwrench
