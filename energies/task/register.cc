// The only file of the task energies that talks to the registry.
#include <memory>

#include "dexwrench/registry.h"
#include "task_energy.h"

namespace dexwrench::plugins {

void register_energy_task(Registry& registry) {
  registry.add<Energy>({"energy.task_cosine",
                        "task-oriented energy (Eq. 9): -sum_k cos(s_Wt(u_k), s_W(u_k)) over the run's K directions",
                        {},
                        [](const Config&) { return std::make_unique<TaskEnergy>(TaskDistance::kCosine); }});
  registry.add<Energy>({"energy.task_l2",
                        "task energy of Ablation 1: sum_k |s_Wt(u_k) - s_W(u_k)|^2",
                        {},
                        [](const Config&) { return std::make_unique<TaskEnergy>(TaskDistance::kL2); }});
}

}  // namespace dexwrench::plugins
