// The only file of contact.pcf that talks to the registry.
#include <cmath>
#include <memory>

#include "dexwrench/registry.h"
#include "pcf.h"

namespace dexwrench::plugins {

void register_contact_pcf(Registry& registry) {
  registry.add<ContactModel>(
      {"contact.pcf",
       "point contact with friction: exact (delta 0) or delta-relaxed support mapping",
       {number_key("delta_deg", 15.0, 0.0, 45.0,
                   "relaxation angle delta of Eq. 7 in degrees; 0 gives the exact mapping (Eq. 6)")},
       [](const Config& config) {
         return std::make_unique<PcfModel>(config.number("delta_deg") * M_PI / 180.0);
       }});
}

}  // namespace dexwrench::plugins
