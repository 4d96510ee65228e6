// The only file of optimizer.annealing that talks to the registry.
#include <memory>

#include "annealing.h"
#include "dexwrench/registry.h"

namespace dexwrench::plugins {

void register_annealing(Registry& registry) {
  registry.add<Optimizer>(
      {"optimizer.annealing",
       "DexGraspNet's optimizer: RMSProp-like steps with a batch-shared running mean, Metropolis "
       "acceptance at a decaying temperature, the problem's random state (contact indices) proposed each step",
       Annealing::keys(), [](const Config& config) { return std::make_unique<Annealing>(config); }});
}

}  // namespace dexwrench::plugins
