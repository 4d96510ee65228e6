// The only file of contact.sfc that talks to the registry.
#include <cmath>
#include <memory>

#include "dexwrench/registry.h"
#include "sfc.h"

namespace dexwrench::plugins {

void register_contact_sfc(Registry& registry) {
  registry.add<ContactModel>(
      {"contact.sfc",
       "soft finger contact (friction plus torsion about the normal): exact or delta-relaxed",
       {number_key("delta_deg", 15.0, 0.0, 45.0,
                   "relaxation angle delta of Eq. 7 in degrees; 0 gives the exact mapping")},
       [](const Config& config) {
         return std::make_unique<SfcModel>(config.number("delta_deg") * M_PI / 180.0);
       }});
}

}  // namespace dexwrench::plugins
