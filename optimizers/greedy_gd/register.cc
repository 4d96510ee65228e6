// The only file of optimizer.greedy_gd that talks to the registry.
#include <memory>

#include "dexwrench/registry.h"
#include "greedy_gd.h"

namespace dexwrench::plugins {

void register_greedy_gd(Registry& registry) {
  registry.add<Optimizer>(
      {"optimizer.greedy_gd",
       "gradient descent with greedy line search: several step sizes tried in parallel, the "
       "best kept per pose (the paper's optimizer)",
       GreedyGd::keys(), [](const Config& config) { return std::make_unique<GreedyGd>(config); }});
}

}  // namespace dexwrench::plugins
