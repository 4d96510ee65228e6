// The one function that talks to dexwrench's registry: the plugin's name, one line for
// `dexwrench plugins`, its keys (checked before create sees them) and how to build it.
#include <memory>

#include "@NAME@.h"
#include "dexwrench/registry.h"

void register_@NAME@(dexwrench::Registry& registry) {
  registry.add<dexwrench::Optimizer>(
      {"optimizer.@NAME@", "normalized gradient descent with a growing / halving step per pose",
       {dexwrench::int_key("iterations", 100, 0, 1000000, "iterations (each: one gradient, one trial step)"),
        dexwrench::number_key("step", 0.01, 1e-9, 10, "first step length in tangent coordinates")},
       [](const dexwrench::Config& config) {
         return std::make_unique<@CLASS@>(config.integer("iterations"), config.number("step"));
       }});
}
