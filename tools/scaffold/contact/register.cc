// The one function that talks to dexwrench's registry: the plugin's name, one line for
// `dexwrench plugins`, its keys (checked before create sees them) and how to build it.
#include <memory>

#include "@NAME@.h"
#include "dexwrench/registry.h"

void register_@NAME@(dexwrench::Registry& registry) {
  registry.add<dexwrench::ContactModel>(
      {"contact.@NAME@", "frictionless point contact: unit normal force, no friction cone",
       // job.synthesis builds the model a second time with delta_deg 0 for its exact metrics.
       {dexwrench::number_key("delta_deg", 0.0, 0.0, 45.0, "relaxation angle; this mapping is exact and ignores it")},
       [](const dexwrench::Config&) { return std::make_unique<@CLASS@>(); }});
}
