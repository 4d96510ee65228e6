// dexwrench_load_replay: the community protocol on exported scenes (`dexwrench mjcf`), every load
// run for its full length, printing the object's pose every 10 steps, for judging rules that
// would end a load early (tools/bench/rest_rule.py). Knows only MuJoCo and the MJCF: key
// "pregrasp", the commands moved in 10 equal stages to the grasp pose's joints (key "grasp"'s
// qpos) over 100 steps and on to key "grasp"'s commands over 100 steps; then from that state
// each of +-x, +-y, +-z at 10 x the object's mass for 500 steps.
//
//   dexwrench_load_replay scene.xml ... > replay.txt
//
// Output, per scene: "scene PATH", then per load "load D" and 50 poses of the object's joint
// (x y z qw qx qy qz, from its rest pose) and "unstable 0|1".
#include <mujoco/mujoco.h>

#include <cstdio>

#include "close_exported.h"
#include <vector>

namespace {

void quiet(const char*) {}

bool bad(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number + d->warning[mjWARN_BADQACC].number > 0;
}

void replay(const char* path) {
  char error[1000] = "";
  mjModel* m = mj_loadXML(path, nullptr, error, sizeof error);
  if (!m) {
    std::fprintf(stderr, "%s: not loaded: %s\n", path, error);
    return;
  }
  mjData* d = mj_makeData(m);
  mjData* settled = mj_makeData(m);
  const int object = mj_name2id(m, mjOBJ_BODY, "object");
  const int qpos = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "object:joint")];
  dexwrench::mujoco_eval::close_exported(m, d, 100);
  std::printf("scene %s\n", path);
  mj_copyData(settled, m, d);
  const double force = 10 * m->body_subtreemass[object];
  for (int load = 0; load < 6; ++load) {
    mj_copyData(d, m, settled);
    d->xfrc_applied[6 * object + load / 2] = (load % 2 ? -1 : 1) * force;
    std::printf("load %d", load);
    for (int s = 1; s <= 500; ++s) {
      mj_step(m, d);
      if (s % 10 == 0)
        for (int c = 0; c < 7; ++c) std::printf(" %.9g", d->qpos[qpos + c]);
    }
    std::printf(" unstable %d\n", bad(d) ? 1 : 0);
  }
  mj_deleteData(settled);
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: dexwrench_load_replay scene.xml ...\n");
    return 2;
  }
  mju_user_warning = quiet;
  for (int i = 1; i < argc; ++i) replay(argv[i]);
  return 0;
}
