// The evaluator.mujoco plugin library: the only file that talks to the registry.
#include <memory>

#include "dexwrench/registry.h"
#include "mujoco_evaluator.h"

namespace dexwrench::plugins {

void register_eval_mujoco(Registry& registry) {
  registry.add<Evaluator>(
      {"evaluator.mujoco",
       "physics check of poses in MuJoCo 2.2.2: hand held, fingers squeezing, the task's opposite "
       "wrench (or six forces) on the object; success if it stays put",
       mujoco_eval::MujocoEvaluator::keys(),
       [](const Config& config) { return std::make_unique<mujoco_eval::MujocoEvaluator>(config); }});
}

}  // namespace dexwrench::plugins
