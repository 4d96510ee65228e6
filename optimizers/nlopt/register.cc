// The only file of optimizer.nlopt that talks to the registry.
#include <memory>

#include "dexwrench/registry.h"
#include "nlopt_optimizer.h"

namespace dexwrench::plugins {

void register_nlopt_optimizer(Registry& registry) {
  registry.add<Optimizer>(
      {"optimizer.nlopt",
       "NLopt local optimizers (LD_LBFGS, LD_MMA, LD_SLSQP, LN_BOBYQA, LN_NELDERMEAD, "
       "LN_COBYLA) in a re-centred tangent chart, one pose after another",
       NloptOptimizer::keys(),
       [](const Config& config) { return std::make_unique<NloptOptimizer>(config); }});
}

}  // namespace dexwrench::plugins
