// dexwrench_mjcf_check: a plain re-reading of exported scenes, independent of the
// evaluator's code: it knows only MuJoCo and the MJCF (key 0, a body named "object").
//
//   dexwrench_mjcf_check [--settle N] [--steps N] [--force F] [--trans M] [--rot DEG]
//                        [--continue] [--verbose] [--trace] [--profile] scene.xml ...
//
// For each scene: reset to key 0 (the grasp pose, the joints commanded as the key says),
// step --settle steps (default 200) with no load, then apply each of +-x, +-y, +-z with
// --force newtons (default 10 x the object's mass) at the object's centre of mass for
// --steps steps (default 500), from the settled state each time (--continue: one after the
// other without going back). Held if the object ends every direction within --trans m
// (default 0.05) and --rot degrees (default 15) of its pose at key 0, and MuJoCo never met
// a bad number. Prints one line per scene and the number held. --trace prints the object's
// motion and the hand-object contacts every 5 steps, after 50 every 50 steps of each load (to see how a grasp fails).
// --profile prints where MuJoCo's time went over all scenes (its own stage timers, per step),
// with the mean contacts, constraint rows and solver iterations per step.
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

void quiet(const char*) {}

struct Options {
  int settle = 200, steps = 500;
  double force = 0, trans = 0.05, rot = 15;
  bool keep_going = false, verbose = false, trace = false, profile = false;
};

// --profile: MuJoCo's stage timers (they run only while mjcb_time is set), summed over scenes.
// Wall clock (a cheap reading; a thread's CPU clock costs a system call, a third of a step
// here): on a shared machine the shares are what to read, not the microseconds.
mjtNum now_us() {
  using namespace std::chrono;
  return duration<double, std::micro>(steady_clock::now().time_since_epoch()).count();
}
struct Profile {
  double timer[mjNTIMER] = {};
  double steps = 0, contacts = 0, rows = 0, iterations = 0;
  // One step's timers (copying mjData copies them too: take differences).
  void step(const mjModel* m, mjData* d) {
    double before[mjNTIMER];
    for (int i = 0; i < mjNTIMER; ++i) before[i] = d->timer[i].duration;
    mj_step(m, d);
    for (int i = 0; i < mjNTIMER; ++i) timer[i] += d->timer[i].duration - before[i];
    steps += 1, contacts += d->ncon, rows += d->nefc, iterations += d->solver_iter;
  }
  void print() const {
    if (steps == 0) return;
    const char* names[mjNTIMER] = {"step", "forward", "inverse", "position", "velocity", "actuation", "acceleration",
                                   "constraint (solver + noslip)", "kinematics", "inertia", "collision",
                                   "make constraints", "project constraints (efc_AR, for noslip)"};
    std::printf("profile: %.0f steps, %.2f us a step; mean %.1f contacts, %.1f constraint rows, %.2f solver iterations\n",
                steps, timer[mjTIMER_STEP] / steps, contacts / steps, rows / steps, iterations / steps);
    for (int i = 1; i < mjNTIMER; ++i)
      if (i != mjTIMER_INVERSE)
        std::printf("  %-42s %8.2f us a step  %5.1f %%\n", names[i], timer[i] / steps, 100 * timer[i] / timer[0]);
  }
};
Profile g_profile;

void step(const mjModel* m, mjData* d, const Options& o) {
  if (o.profile) g_profile.step(m, d);
  else mj_step(m, d);
}

bool bad(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number + d->warning[mjWARN_BADQACC].number > 0;
}

// Object displacement (m) and rotation (deg) from its pose p0, q0.
void moved(const mjData* d, int body, const double* p0, const double* q0, double* dist, double* angle) {
  const double* p = d->xpos + 3 * body;
  const double* q = d->xquat + 4 * body;
  *dist = std::sqrt((p[0] - p0[0]) * (p[0] - p0[0]) + (p[1] - p0[1]) * (p[1] - p0[1]) + (p[2] - p0[2]) * (p[2] - p0[2]));
  const double dot = std::abs(q[0] * q0[0] + q[1] * q0[1] + q[2] * q0[2] + q[3] * q0[3]);
  *angle = 2 * std::acos(std::fmin(1.0, dot)) * 180 / M_PI;
}

void print_contacts(const mjModel* m, mjData* d, int object) {
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    if (b1 != object && b2 != object) continue;
    double f[6];
    mj_contactForce(m, d, i, f);
    const int hand = b1 == object ? b2 : b1;
    std::printf("    contact %-28s dist %+.2f mm  normal force %.3f N\n", mj_id2name(m, mjOBJ_BODY, hand), 1e3 * c.dist, f[0]);
  }
}

bool check(const char* path, const Options& o) {
  char error[1000] = "";
  mjModel* m = mj_loadXML(path, nullptr, error, sizeof error);
  if (!m) {
    std::printf("%s: not loaded: %s\n", path, error);
    return false;
  }
  mjData* d = mj_makeData(m);
  mjData* settled = mj_makeData(m);
  const int object = mj_name2id(m, mjOBJ_BODY, "object");
  bool held = object >= 0 && m->nkey > 0;
  std::string why = held ? "" : "no body 'object' or no keyframe";
  double worst_dist = 0, worst_angle = 0;
  if (held) {
    const double force = o.force > 0 ? o.force : 10 * m->body_subtreemass[object];
    mj_resetDataKeyframe(m, d, 0);
    mj_forward(m, d);
    double p0[3], q0[4];
    std::memcpy(p0, d->xpos + 3 * object, sizeof p0);
    std::memcpy(q0, d->xquat + 4 * object, sizeof q0);
    if (o.verbose) {
      std::printf("  at key 0:\n");
      print_contacts(m, d, object);
    }
    for (int s = 0; s < o.settle && !bad(d); ++s) step(m, d, o);
    if (o.verbose) {
      double dist, angle;
      moved(d, object, p0, q0, &dist, &angle);
      std::printf("  settled (object moved %.2f mm, turned %.2f deg):\n", 1e3 * dist, angle);
      print_contacts(m, d, object);
    }
    mj_copyData(settled, m, d);
    for (int dir = 0; dir < 6 && held; ++dir) {
      if (!o.keep_going) mj_copyData(d, m, settled);
      mju_zero(d->xfrc_applied, 6 * m->nbody);
      d->xfrc_applied[6 * object + dir / 2] = (dir % 2 ? -1 : 1) * force;
      for (int s = 0; s < o.steps && !bad(d); ++s) {
        step(m, d, o);
        if (o.trace && ((s + 1) % 50 == 0 || (s < 50 && (s + 1) % 5 == 0))) {
          double dist, angle;
          moved(d, object, p0, q0, &dist, &angle);
          std::printf("  load %d, step %d: moved %.2f mm, turned %.2f deg\n", dir, s + 1, 1e3 * dist, angle);
          print_contacts(m, d, object);
        }
      }
      double dist, angle;
      moved(d, object, p0, q0, &dist, &angle);
      worst_dist = std::fmax(worst_dist, dist), worst_angle = std::fmax(worst_angle, angle);
      static const char* names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
      if (bad(d)) held = false, why = std::string("unstable under ") + names[dir];
      else if (dist >= o.trans || angle >= o.rot) held = false, why = std::string("moved under ") + names[dir];
    }
  }
  std::printf("%s: %s  (moved %.1f mm, turned %.1f deg)%s%s\n", path, held ? "held" : "FAILED", 1e3 * worst_dist,
              worst_angle, why.empty() ? "" : ": ", why.c_str());
  mj_deleteData(settled);
  mj_deleteData(d);
  mj_deleteModel(m);
  return held;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<const char*> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "dexwrench_mjcf_check: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--settle") o.settle = std::atoi(value());
    else if (a == "--steps") o.steps = std::atoi(value());
    else if (a == "--force") o.force = std::atof(value());
    else if (a == "--trans") o.trans = std::atof(value());
    else if (a == "--rot") o.rot = std::atof(value());
    else if (a == "--continue") o.keep_going = true;
    else if (a == "--verbose") o.verbose = true;
    else if (a == "--trace") o.trace = o.verbose = true;
    else if (a == "--profile") o.profile = true, mjcb_time = now_us;
    else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "dexwrench_mjcf_check: unknown option %s\n", a.c_str());
      return 2;
    } else files.push_back(argv[i]);
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: dexwrench_mjcf_check [options] scene.xml ...\n");
    return 2;
  }
  mju_user_warning = quiet;
  int held = 0;
  for (const char* f : files) held += check(f, o);
  std::printf("held %d of %zu\n", held, files.size());
  g_profile.print();
  return held == static_cast<int>(files.size()) ? 0 : 1;
}
