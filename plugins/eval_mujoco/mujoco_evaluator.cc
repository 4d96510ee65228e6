#include "mujoco_evaluator.h"

#include <mujoco/mujoco.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>

#include "dexwrench/error.h"

namespace dexwrench::mujoco_eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// MuJoCo's warnings go to the pose being simulated on this thread (PoseOutcome::log),
// never to stderr or a MUJOCO_LOG.TXT in the current folder.
thread_local std::string* t_log = nullptr;
void on_warning(const char* message) {
  if (t_log && t_log->size() < 4096) *t_log += std::string(message) + "\n";
}
int contact_filter(const mjModel* m, mjData* d, int g1, int g2);
void install_hooks() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = on_warning;
    mjcb_contactfilter = contact_filter;
  });
}

// Hand sphere - object piece pairs that cannot touch, dropped before MuJoCo's convex
// collider (libccd's MPR, most of the collision time) runs on them: the sphere's centre is
// farther from the piece's bounding box, in the piece's frame, than the sphere's radius
// plus the contact margin plus 0.1 mm. MuJoCo's bounding-sphere test lets such pairs
// through near elongated pieces and around the convex pieces of a non-convex object. Every
// other pair gets MuJoCo's own filter (contype / conaffinity, same and parent weld bodies),
// so the contacts, and with them the simulation, are bit for bit those without the cull.
// The callback is MuJoCo's one global hook; it culls only on the model whose boxes this
// thread holds (any other model gets MuJoCo's filter alone).
struct PieceBoxes {
  const mjModel* model = nullptr;
  std::vector<double> box;  // per geom: centre [3] and half sizes [3] in the geom's frame (meshes)

  explicit PieceBoxes(const mjModel* m) : model(m), box(6 * m->ngeom, 0) {
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_type[g] != mjGEOM_MESH) continue;
      const int mesh = m->geom_dataid[g];
      const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      double lo[3] = {v[0], v[1], v[2]}, hi[3] = {v[0], v[1], v[2]};
      for (int i = 1; i < m->mesh_vertnum[mesh]; ++i)
        for (int c = 0; c < 3; ++c) lo[c] = std::min<double>(lo[c], v[3 * i + c]), hi[c] = std::max<double>(hi[c], v[3 * i + c]);
      for (int c = 0; c < 3; ++c) box[6 * g + c] = 0.5 * (lo[c] + hi[c]), box[6 * g + 3 + c] = 0.5 * (hi[c] - lo[c]);
    }
  }
};
thread_local const PieceBoxes* t_boxes = nullptr;

// True if sphere geom s cannot touch mesh geom b.
bool apart(const mjModel* m, const mjData* d, const double* box, int s, int b) {
  const mjtNum* p = d->geom_xpos + 3 * s;
  const mjtNum* o = d->geom_xpos + 3 * b;
  const mjtNum* R = d->geom_xmat + 9 * b;  // local -> world, row-major
  const double dif[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
  double outside = 0;
  for (int c = 0; c < 3; ++c) {
    const double local = R[c] * dif[0] + R[3 + c] * dif[1] + R[6 + c] * dif[2];
    const double e = std::abs(local - box[c]) - box[3 + c];
    if (e > 0) outside += e * e;
  }
  const double reach = m->geom_size[3 * s] + std::max(m->geom_margin[s], m->geom_margin[b]) + 1e-4;
  return outside > reach * reach;
}

int contact_filter(const mjModel* m, mjData* d, int g1, int g2) {
  // MuJoCo's own filter (engine_collision_driver.c, mj_contactFilter).
  if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) && !(m->geom_contype[g2] & m->geom_conaffinity[g1])) return 1;
  const int w1 = m->body_weldid[m->geom_bodyid[g1]], w2 = m->body_weldid[m->geom_bodyid[g2]];
  if (w1 == w2) return 1;
  const bool filterparent = !(m->opt.disableflags & mjDSBL_FILTERPARENT) && w1 && w2;
  if (filterparent && (w1 == m->body_weldid[m->body_parentid[w2]] || w2 == m->body_weldid[m->body_parentid[w1]]))
    return 1;
  // The cull.
  if (!t_boxes || t_boxes->model != m || (m->opt.enableflags & mjENBL_OVERRIDE)) return 0;
  const int t1 = m->geom_type[g1], t2 = m->geom_type[g2];
  if (t1 == mjGEOM_SPHERE && t2 == mjGEOM_MESH) return apart(m, d, t_boxes->box.data() + 6 * g2, g1, g2);
  if (t2 == mjGEOM_SPHERE && t1 == mjGEOM_MESH) return apart(m, d, t_boxes->box.data() + 6 * g1, g2, g1);
  return 0;
}

// MJCF text -> model, through a virtual file (no file on disk).
ModelPtr load_model(const std::string& xml) {
  install_hooks();
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  const char* name = "dexwrench_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw Error("evaluator.mujoco: cannot create the virtual scene file");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* model = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!model) throw Error(std::string("evaluator.mujoco: MuJoCo rejected the scene: ") + error);
  return ModelPtr(model);
}

// Where the scene's pieces sit in the model.
struct Layout {
  std::vector<int> hand_qpos;  // per HandJoint: qpos address, -1 for fixed joints
  int mocap = 0;
  int root_qpos = -1;  // the welded root's free joint, -1 when the root is the mocap body
  int object_body = 0;
  int object_qpos = 0;
  int object_dof = 0;

  Layout(const mjModel* m, const HandModel& hand) {
    for (const HandJoint& j : hand.joints) {
      if (j.type == JointType::kFixed) {
        hand_qpos.push_back(-1);
        continue;
      }
      const int id = mj_name2id(m, mjOBJ_JOINT, ("hand:" + j.name).c_str());
      hand_qpos.push_back(id < 0 ? -1 : m->jnt_qposadr[id]);
    }
    const int root = mj_name2id(m, mjOBJ_JOINT, "hand:root");
    if (root >= 0) root_qpos = m->jnt_qposadr[root];
    const int mocap_body = mj_name2id(m, mjOBJ_BODY, "hand:mocap");
    mocap = m->body_mocapid[mocap_body >= 0 ? mocap_body
                                            : mj_name2id(m, mjOBJ_BODY, ("hand:" + hand.links[0].name).c_str())];
    object_body = mj_name2id(m, mjOBJ_BODY, "object");
    const int joint = mj_name2id(m, mjOBJ_JOINT, "object:joint");
    object_qpos = m->jnt_qposadr[joint];
    object_dof = m->jnt_dofadr[joint];
  }
};

// The angle (or travel) of joint j at q [7 + n]: its offset plus its dofs' terms.
double joint_value(const HandModel& hand, int j, const double* q) {
  double value = hand.joints[j].offset;
  for (const JointTerm& t : hand.joints[j].terms) value += t.coefficient * q[7 + t.dof];
  return value;
}

// The actuators' commands for q: each dof's actuator sits on that dof's joint and is
// commanded to the joint's value at q (the dof itself, except on coupled joints such as
// Shadow's J1 and J2, both at (q_J1 + q_J2) / 2, so that no actuator fights the coupling).
void set_ctrl(mjData* d, const HandModel& hand, const double* q) {
  for (int a = 0; a < hand.dof_count(); ++a) d->ctrl[a] = joint_value(hand, hand.dofs[a].joint, q);
}

// Resets the state: hand root at root[7], its joints at `joints` (a q [7 + n]), commanded
// to `ctrl` (a q); the object at rest.
void set_state(const mjModel* m, mjData* d, const Layout& layout, const HandModel& hand, const double* root,
               const double* joints, const double* ctrl) {
  mj_resetData(m, d);
  double quat[4] = {root[3], root[4], root[5], root[6]};
  mju_normalize4(quat);
  for (int c = 0; c < 3; ++c) d->mocap_pos[3 * layout.mocap + c] = root[c];
  for (int c = 0; c < 4; ++c) d->mocap_quat[4 * layout.mocap + c] = quat[c];
  if (layout.root_qpos >= 0) {
    for (int c = 0; c < 3; ++c) d->qpos[layout.root_qpos + c] = root[c];
    for (int c = 0; c < 4; ++c) d->qpos[layout.root_qpos + 3 + c] = quat[c];
  }
  for (std::size_t j = 0; j < hand.joints.size(); ++j)
    if (layout.hand_qpos[j] >= 0) d->qpos[layout.hand_qpos[j]] = joint_value(hand, static_cast<int>(j), joints);
  set_ctrl(d, hand, ctrl);
  mj_forward(m, d);
}

// Deepest hand-object penetration among the current contacts (m).
double penetration(const mjModel* m, const mjData* d) {
  double depth = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool hand1 = m->geom_contype[c.geom1] == 1, hand2 = m->geom_contype[c.geom2] == 1;
    if (hand1 != hand2) depth = std::max(depth, -c.dist);
  }
  return depth;
}

// False once MuJoCo has met a bad position, velocity or acceleration: it then resets the
// state to the model's reference (object back at rest, load cleared), which must not pass
// for a held object.
bool stable(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
             d->warning[mjWARN_BADQACC].number ==
         0;
}

bool step(const mjModel* m, mjData* d, int steps) {
  for (int s = 0; s < steps; ++s) {
    mj_step(m, d);
    if (!stable(d)) return false;
  }
  return true;
}

// Drives the joints' commands from q `from` to q `to` in `stages` equal stages over
// `steps` steps, as the benchmark interpolates its control.
bool drive(const mjModel* m, mjData* d, const HandModel& hand, const double* from, const double* to, int steps) {
  const int stages = std::min(10, std::max(1, steps));
  for (int s = 1; s <= stages; ++s) {
    const double f = static_cast<double>(s) / stages;
    for (int a = 0; a < hand.dof_count(); ++a) {
      const int j = hand.dofs[a].joint;
      d->ctrl[a] = joint_value(hand, j, from) + f * (joint_value(hand, j, to) - joint_value(hand, j, from));
    }
    if (!step(m, d, steps * s / stages - steps * (s - 1) / stages)) return false;
  }
  return true;
}

struct Load {
  std::string name;
  double wrench[6] = {0, 0, 0, 0, 0, 0};  // free object: world force and torque at the COM
  double generalized = 0;                 // hinge / slide: along the joint
};

struct Limits {
  Protocol protocol;
  int steps;
  double max_translation;
  double force;
};

std::vector<Load> loads_of(const EvalScene& scene, const TestSettings& t, const Limits& limits) {
  std::vector<Load> loads;
  if (scene.articulation.type != "free") {
    Load l;
    l.name = scene.articulation.type == "hinge" ? "torque against the turn" : "force against the slide";
    l.generalized = -(scene.articulation.type == "hinge" ? t.torque : limits.force);
    return {l};
  }
  if (scene.tws.gamma >= kPi - 1e-6) {  // force closure: six forces in turn
    const char* names[6] = {"force +x", "force -x", "force +y", "force -y", "force +z", "force -z"};
    for (int i = 0; i < 6; ++i) {
      Load l;
      l.name = names[i];
      l.wrench[i / 2] = (i % 2 ? -1 : 1) * limits.force;
      loads.push_back(l);
    }
    return loads;
  }
  Load l;
  l.name = "task wrench";
  for (int c = 0; c < 3; ++c) {
    l.wrench[c] = -limits.force * scene.tws.w[c];
    l.wrench[3 + c] = -t.torque * scene.tws.w[3 + c];
  }
  return {l};
}

// How far the object has moved from rest (on a joint: only giving way against the task).
struct Motion {
  double moved = 0, turned = 0;
};
Motion motion(const EvalScene& scene, const mjData* d, const Layout& layout) {
  const double* x = d->qpos + layout.object_qpos;
  Motion out;
  if (scene.articulation.type == "free") {
    out.moved = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    const double norm = std::sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
    out.turned = 2 * std::acos(std::min(1.0, std::abs(x[3]) / norm));
  } else if (scene.articulation.type == "hinge") {
    out.turned = std::max(0.0, -x[0]);  // turning further is the task
  } else {
    out.moved = std::max(0.0, -x[0]);
  }
  return out;
}

struct PoseRun {
  const mjModel* m;
  mjData* d;
  mjData* settled;  // the state after the closing phases, shared by every load
  const Layout& layout;
  const EvalScene& scene;
  const TestSettings& t;
  const Limits& limits;
  const std::vector<Load>& loads;

  // Records the motion; true if it is within the limits.
  bool within(PoseOutcome& out) const {
    const Motion now = motion(scene, d, layout);
    out.translation = std::max(out.translation, now.moved);
    out.rotation = std::max(out.rotation, now.turned);
    return now.moved <= limits.max_translation && now.turned <= t.max_rotation;
  }

  // The load acts for `steps` steps; the check every `check_every` steps ends it early.
  std::string hold(const Load& load, PoseOutcome& out) const {
    if (scene.articulation.type == "free") std::copy(load.wrench, load.wrench + 6, d->xfrc_applied + 6 * layout.object_body);
    else d->qfrc_applied[layout.object_dof] = load.generalized;
    const int every = std::max(1, t.check_every);
    for (int s = 0; s < limits.steps; s += every) {
      if (!step(m, d, std::min(every, limits.steps - s))) return "unstable";
      if (!within(out)) return load.name;
    }
    return "";
  }

  PoseOutcome operator()(const double* pregrasp, const double* grasp, const double* squeeze) const {
    PoseOutcome out;
    t_log = &out.log;
    out.failure = run(pregrasp, grasp, squeeze, out);
    out.success = out.failure.empty();
    t_log = nullptr;
    return out;
  }

  std::string run(const double* pregrasp, const double* grasp, const double* squeeze, PoseOutcome& out) const {
    const HandModel& hand = scene.hand;
    set_state(m, d, layout, hand, grasp, grasp, grasp);
    out.penetration = penetration(m, d);
    if (out.penetration > t.max_penetration) return "penetration";
    const double* target = squeezes(scene, t) ? squeeze : grasp;
    if (limits.protocol == Protocol::kImmediate) {
      for (const Load& load : loads) {
        set_state(m, d, layout, hand, grasp, grasp, target);
        const std::string failure = hold(load, out);
        if (!failure.empty()) return failure;
      }
      return "";
    }
    set_state(m, d, layout, hand, grasp, pregrasp, pregrasp);
    if (!drive(m, d, hand, pregrasp, grasp, t.phase_steps) || !drive(m, d, hand, grasp, target, t.phase_steps))
      return "unstable";
    if (!within(out)) return "grip";
    mj_copyData(settled, m, d);
    for (const Load& load : loads) {
      mj_copyData(d, m, settled);
      const std::string failure = hold(load, out);
      if (!failure.empty()) return failure;
    }
    return "";
  }

  static bool squeezes(const EvalScene& scene, const TestSettings& t) {
    const bool free = scene.articulation.type == "free";
    return t.squeeze == "always" || (t.squeeze == "auto" && (!free || scene.tws.gamma >= kPi - 1e-6));
  }
};

Limits limits_of(Protocol protocol, const TestSettings& t, const SceneSettings& s) {
  const bool community = protocol == Protocol::kCommunity;
  return {protocol, t.steps > 0 ? t.steps : (community ? 500 : 200),
          t.max_translation > 0 ? t.max_translation : (community ? 0.05 : 0.02),
          t.force > 0 ? t.force : 10 * s.object_mass};
}

std::string numbers(const mjtNum* values, int count) {
  std::string out;
  char number[32];
  for (int i = 0; i < count; ++i) {
    std::snprintf(number, sizeof number, "%s%.9g", i ? " " : "", values[i]);
    out += number;
  }
  return out;
}

const char* protocol_name(Protocol p) {
  return p == Protocol::kCommunity ? "community" : p == Protocol::kSettled ? "settled" : "immediate";
}

}  // namespace

std::vector<ConfigKey> MujocoEvaluator::keys() {
  return {string_key("protocol", "auto", {"auto", "community", "settled", "immediate"},
                     "test sequence: community (close pregrasp -> grasp -> squeeze, then six forces of 10 m N, "
                     "500 steps each), settled (the same closing, then the task's load), immediate (the load "
                     "from the first step, root held exactly); auto: community for force closure, else settled"),
          number_key("timestep", 0.004, 1e-5, 0.1, "simulation step (s)"),
          string_key("integrator", "Euler", {"Euler", "implicit", "RK4"},
                     "MuJoCo integrator (Euler treats joint damping implicitly; implicit also the actuators)"),
          int_key("steps", 0, 0, 1000000, "steps of each load; 0: 500 (community), 200 (otherwise)"),
          int_key("phase_steps", 100, 1, 100000, "steps of each closing phase (pregrasp -> grasp, grasp -> squeeze)"),
          int_key("check_every", 50, 1, 1000000, "steps between the checks that end a failing load early"),
          number_key("force", 0, 0, 1000, "magnitude of test forces (N); 0: 10 x object_mass"),
          number_key("torque", 0.05, 0, 100, "magnitude of test torques (N m)"),
          number_key("max_translation", 0, 0, 10,
                     "a test fails if the object moves more (m); 0: 0.05 (community), 0.02 (otherwise)"),
          number_key("max_rotation_deg", 15, 0, 180, "a test fails if the object turns more (degrees)"),
          number_key("max_penetration", 0.01, 0, 1, "poses penetrating deeper fail before any test (m)"),
          number_key("kp", 5, 1e-6, 1e6, "position actuator gain (N m / rad)"),
          number_key("force_limit", 2, 1e-6, 1e6, "actuator force range (N m)"),
          number_key("joint_damping", 0.05, 0, 1e3, "hand joint damping"),
          int_key("condim", 4, 1, 6, "contact dimension: 3 = point contact with friction, 4 = plus torsion"),
          number_key("mu", 0, 0, 10, "tangential friction; 0 = the task's mu"),
          number_key("torsional_friction", 0.02, 0, 10, "torsional friction coefficient (condim >= 4)"),
          number_key("impratio", 10, 1, 1000, "friction-to-normal impedance ratio (elliptic cones)"),
          int_key("noslip_iterations", 2, 0, 1000, "noslip solver iterations (stop creeping under small loads)"),
          number_key("object_mass", 0.1, 1e-6, 1000, "object mass (kg)"),
          number_key("object_damping", 0, 0, 1e3, "damping of the object's hinge or slide"),
          int_key("threads", 0, 0, 1024, "poses evaluated in parallel; 0 = OpenMP's default"),
          bool_key("cull", true,
                   "skip the collision tests of hand spheres that are farther from an object piece's bounding box "
                   "than their radius (they cannot touch: the same contacts and results, less time)"),
          string_key("squeeze", "auto", {"auto", "always", "never"},
                     "command the squeeze pose (auto: for force closure and jointed objects; a free object "
                     "under a one-sided task is held at the grasp pose)")};
}

MujocoEvaluator::MujocoEvaluator(const Config& c) {
  scene_.timestep = c.number("timestep");
  scene_.integrator = c.string("integrator");
  scene_.impratio = c.number("impratio");
  scene_.noslip_iterations = static_cast<int>(c.integer("noslip_iterations"));
  scene_.condim = static_cast<int>(c.integer("condim"));
  require(scene_.condim == 1 || scene_.condim == 3 || scene_.condim == 4 || scene_.condim == 6,
          c.where("condim") + ": expected 1, 3, 4 or 6, got " + std::to_string(scene_.condim));
  scene_.mu = c.number("mu");
  scene_.torsional = c.number("torsional_friction");
  scene_.kp = c.number("kp");
  scene_.force_limit = c.number("force_limit");
  scene_.joint_damping = c.number("joint_damping");
  scene_.object_mass = c.number("object_mass");
  scene_.object_damping = c.number("object_damping");
  tests_.protocol = c.string("protocol");
  tests_.steps = static_cast<int>(c.integer("steps"));
  tests_.phase_steps = static_cast<int>(c.integer("phase_steps"));
  tests_.check_every = static_cast<int>(c.integer("check_every"));
  tests_.force = c.number("force");
  tests_.torque = c.number("torque");
  tests_.max_translation = c.number("max_translation");
  tests_.max_rotation = c.number("max_rotation_deg") * kPi / 180;
  tests_.max_penetration = c.number("max_penetration");
  tests_.threads = static_cast<int>(c.integer("threads"));
  tests_.cull = c.boolean("cull");
  tests_.squeeze = c.string("squeeze");
}

Protocol MujocoEvaluator::protocol(const EvalScene& scene) const {
  if (tests_.protocol == "community") return Protocol::kCommunity;
  if (tests_.protocol == "settled") return Protocol::kSettled;
  if (tests_.protocol == "immediate") return Protocol::kImmediate;
  return scene.tws.gamma >= kPi - 1e-6 && scene.articulation.type == "free" ? Protocol::kCommunity
                                                                           : Protocol::kSettled;
}

SceneSettings MujocoEvaluator::scene_settings(const EvalScene& scene) const {
  SceneSettings s = scene_;
  // The first protocol's scene as it was: the root is the mocap body, default contacts.
  s.weld_root = s.stiff_hand = protocol(scene) != Protocol::kImmediate;
  return s;
}

std::vector<PoseOutcome> MujocoEvaluator::evaluate(const EvalScene& scene, const EvalPoses& poses) const {
  const std::string& type = scene.articulation.type;
  require(type == "free" || type == "hinge" || type == "slide",
          "evaluator.mujoco: articulation must be free, hinge or slide, got \"" + type + "\"");
  const SceneSettings settings = scene_settings(scene);
  const ModelPtr model = load_model(scene_mjcf(scene, settings, nullptr));
  const Layout layout(model.get(), scene.hand);
  const Limits limits = limits_of(protocol(scene), tests_, settings);
  const std::vector<Load> loads = loads_of(scene, tests_, limits);
  const int n = scene.hand.q_size();
  const PieceBoxes boxes(model.get());
  std::vector<PoseOutcome> out(poses.batch);
#pragma omp parallel num_threads(tests_.threads > 0 ? tests_.threads : omp_get_max_threads())
  {
    t_boxes = tests_.cull ? &boxes : nullptr;
    DataPtr data(mj_makeData(model.get())), settled(mj_makeData(model.get()));
    const PoseRun run{model.get(), data.get(), settled.get(), layout, scene, tests_, limits, loads};
#pragma omp for schedule(dynamic)
    for (std::int64_t b = 0; b < poses.batch; ++b)
      out[b] = run(poses.pregrasp + n * b, poses.grasp + n * b, poses.squeeze + n * b);
    t_boxes = nullptr;
  }
  return out;
}

std::string MujocoEvaluator::export_scene(const EvalScene& scene, const EvalPoses& pose) const {
  require(pose.batch == 1, "evaluator.mujoco: export_scene takes one pose");
  const SceneSettings settings = scene_settings(scene);
  const Protocol p = protocol(scene);
  const Limits limits = limits_of(p, tests_, settings);
  std::string xml = scene_mjcf(scene, settings, pose.grasp);
  const ModelPtr model = load_model(xml);
  const Layout layout(model.get(), scene.hand);
  DataPtr data(mj_makeData(model.get()));
  const double* target = PoseRun::squeezes(scene, tests_) ? pose.squeeze : pose.grasp;

  // Keyframes: "grasp" first (tools open key 0: the grasp pose, the joints commanded to the
  // squeeze pose), then "pregrasp", where the evaluator's closing phases start.
  const auto key = [&](const char* name, const double* joints, const double* ctrl) {
    set_state(model.get(), data.get(), layout, scene.hand, pose.grasp, joints, ctrl);
    return std::string("    <key name=\"") + name + "\" qpos=\"" + numbers(data->qpos, model->nq) + "\" ctrl=\"" +
           numbers(data->ctrl, model->nu) + "\" mpos=\"" + numbers(data->mocap_pos, 3 * model->nmocap) +
           "\" mquat=\"" + numbers(data->mocap_quat, 4 * model->nmocap) + "\"/>\n";
  };
  std::string keys = "  <keyframe>\n" + key("grasp", pose.grasp, target) + key("pregrasp", pose.pregrasp, pose.pregrasp) +
                     "  </keyframe>\n";

  // The test itself, for whoever re-runs it (numbers also as <custom> data).
  char test[1024];
  const std::vector<Load> loads = loads_of(scene, tests_, limits);
  std::snprintf(test, sizeof test,
                "  <!-- dexwrench evaluation, protocol %s: %s; then %s (%zu load%s: %s%s), %d steps each, from the "
                "same settled state; a load fails once body 'object' moves more than %g m or turns more than %g "
                "deg from rest. -->\n",
                protocol_name(p),
                p == Protocol::kImmediate
                    ? "key 'grasp' (joints commanded to the squeeze pose), the load from the first step"
                    : "from key 'pregrasp', the commands move linearly to the grasp pose (phase_steps) and on to "
                      "key 'grasp''s ctrl (phase_steps)",
                "each load in turn", loads.size(), loads.size() == 1 ? "" : "s", loads[0].name.c_str(),
                loads.size() > 1 ? ", ..." : "", limits.steps, limits.max_translation, tests_.max_rotation * 180 / kPi);
  char custom[512];
  std::snprintf(custom, sizeof custom,
                "  <custom>\n    <numeric name=\"dexwrench_phase_steps\" data=\"%d\"/>\n"
                "    <numeric name=\"dexwrench_load_steps\" data=\"%d\"/>\n"
                "    <numeric name=\"dexwrench_force\" data=\"%.9g\"/>\n"
                "    <numeric name=\"dexwrench_torque\" data=\"%.9g\"/>\n"
                "    <text name=\"dexwrench_protocol\" data=\"%s\"/>\n  </custom>\n",
                p == Protocol::kImmediate ? 0 : tests_.phase_steps, limits.steps, limits.force, tests_.torque,
                protocol_name(p));
  xml.insert(xml.find('\n') + 1, test);
  xml.insert(xml.rfind("</mujoco>"), custom + keys);
  return xml;
}

}  // namespace dexwrench::mujoco_eval
