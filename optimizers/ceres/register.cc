// The only file of optimizer.ceres that talks to the registry.
#include <memory>

#include "ceres_optimizer.h"
#include "dexwrench/registry.h"

namespace dexwrench::plugins {

void register_ceres_optimizer(Registry& registry) {
  registry.add<Optimizer>(
      {"optimizer.ceres",
       "Ceres GradientProblemSolver (L-BFGS with Wolfe line search by default) on the pose "
       "manifold, one pose after another",
       CeresOptimizer::keys(),
       [](const Config& config) { return std::make_unique<CeresOptimizer>(config); }});
}

}  // namespace dexwrench::plugins
