// The only file of optimizer.bodex that talks to the registry.
#include <memory>

#include "bodex_optimizer.h"
#include "dexwrench/registry.h"

namespace dexwrench::plugins {

void register_optimizer_bodex(Registry& registry) {
  registry.add<Optimizer>(
      {"optimizer.bodex",
       "BODex's optimizer: gradient normalized per group, momentum 0.9, one step per group, step decay "
       "(x0.95 every 50 iterations), the last iterate",
       BodexOptimizer::keys(), [](const Config& config) { return std::make_unique<BodexOptimizer>(config); }});
}

}  // namespace dexwrench::plugins
