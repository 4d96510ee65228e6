// The closing phases of an exported scene (`dexwrench mjcf`), read from its MJCF alone, for
// the checks that must not share the evaluator's code (the export test, dexwrench_load_replay):
// from key "pregrasp", the commands move in 10 equal stages to the grasp pose's joints (key
// "grasp"'s qpos) over `phase_steps`, then on to key "grasp"'s commands over `phase_steps`.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

namespace dexwrench::mujoco_eval {

inline void close_exported(const mjModel* m, mjData* d, int phase_steps) {
  const int grasp = mj_name2id(m, mjOBJ_KEY, "grasp"), pregrasp = mj_name2id(m, mjOBJ_KEY, "pregrasp");
  std::vector<double> to_grasp(m->nu), to_squeeze(m->nu), from(m->nu);
  for (int a = 0; a < m->nu; ++a) {
    to_grasp[a] = m->key_qpos[grasp * m->nq + m->jnt_qposadr[m->actuator_trnid[2 * a]]];
    to_squeeze[a] = m->key_ctrl[grasp * m->nu + a];
    from[a] = m->key_ctrl[pregrasp * m->nu + a];
  }
  mj_resetDataKeyframe(m, d, pregrasp);
  mj_forward(m, d);
  for (const auto* target : {&to_grasp, &to_squeeze}) {
    for (int s = 1; s <= 10; ++s) {
      for (int a = 0; a < m->nu; ++a) d->ctrl[a] = from[a] + s / 10.0 * ((*target)[a] - from[a]);
      for (int k = 0; k < phase_steps / 10; ++k) mj_step(m, d);
    }
    from = *target;
  }
}

}  // namespace dexwrench::mujoco_eval
