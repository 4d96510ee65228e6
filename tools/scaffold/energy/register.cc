// The one function that talks to dexwrench's registry: the plugin's name, one line for
// `dexwrench plugins`, its keys (checked before create sees them) and how to build it.
#include <memory>

#include "@NAME@.h"
#include "dexwrench/registry.h"

void register_@NAME@(dexwrench::Registry& registry) {
  registry.add<dexwrench::Energy>(
      {"energy.@NAME@", "keeps the task fingers' contact points at a height: sum of squared gaps (m^2)",
       {dexwrench::number_key("height", 0.0, -1.0, 1.0, "height of the contact points in the object frame, metres")},
       [](const dexwrench::Config& config) { return std::make_unique<@CLASS@>(config.number("height")); }});
}
