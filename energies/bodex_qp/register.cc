// The only file of energy.bodex_qp that talks to the registry.
#include <memory>

#include "bodex_qp.h"
#include "dexwrench/registry.h"

namespace dexwrench::plugins {

void register_energy_bodex_qp(Registry& registry) {
  registry.add<Energy>({"energy.bodex_qp",
                        "BODex's bilevel grasp energy: mean over target wrenches t of min_f |G f - beta t|^2 + "
                        "regularization over friction-pyramid forces (a QP per pose and wrench)",
                        BodexQpEnergy::keys(),
                        [](const Config& config) { return std::make_unique<BodexQpEnergy>(config); }});
}

}  // namespace dexwrench::plugins
