#include "mujoco_evaluator.h"

#include <mujoco/mujoco.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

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

// MJCF text -> model, through a virtual file (no file on disk).
ModelPtr load_model(const std::string& xml) {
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
    mocap = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, ("hand:" + hand.links[0].name).c_str())];
    object_body = mj_name2id(m, mjOBJ_BODY, "object");
    const int joint = mj_name2id(m, mjOBJ_JOINT, "object:joint");
    object_qpos = m->jnt_qposadr[joint];
    object_dof = m->jnt_dofadr[joint];
  }
};

// Puts the hand at pose q (fingers at q, commanded to `squeeze`) and the object at rest.
void set_pose(const mjModel* m, mjData* d, const Layout& layout, const HandModel& hand, const double* q,
              const double* squeeze) {
  mj_resetData(m, d);
  double quat[4] = {q[3], q[4], q[5], q[6]};
  mju_normalize4(quat);
  for (int c = 0; c < 3; ++c) d->mocap_pos[3 * layout.mocap + c] = q[c];
  for (int c = 0; c < 4; ++c) d->mocap_quat[4 * layout.mocap + c] = quat[c];
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    if (layout.hand_qpos[j] < 0) continue;
    double value = hand.joints[j].offset;
    for (const JointTerm& t : hand.joints[j].terms) value += t.coefficient * q[7 + t.dof];
    d->qpos[layout.hand_qpos[j]] = value;
  }
  for (int a = 0; a < hand.dof_count(); ++a) d->ctrl[a] = squeeze[7 + a];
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

struct Load {
  std::string name;
  double wrench[6] = {0, 0, 0, 0, 0, 0};  // free object: world force and torque at the COM
  double generalized = 0;                 // hinge / slide: along the joint
};

std::vector<Load> loads_of(const EvalScene& scene, const TestSettings& t) {
  std::vector<Load> loads;
  if (scene.articulation.type != "free") {
    Load l;
    l.name = scene.articulation.type == "hinge" ? "torque against the turn" : "force against the slide";
    l.generalized = -(scene.articulation.type == "hinge" ? t.torque : t.force);
    return {l};
  }
  if (scene.tws.gamma >= kPi - 1e-6) {  // force closure: six forces in turn
    const char* names[6] = {"force +x", "force -x", "force +y", "force -y", "force +z", "force -z"};
    for (int i = 0; i < 6; ++i) {
      Load l;
      l.name = names[i];
      l.wrench[i / 2] = (i % 2 ? -1 : 1) * t.force;
      loads.push_back(l);
    }
    return loads;
  }
  Load l;
  l.name = "task wrench";
  for (int c = 0; c < 3; ++c) {
    l.wrench[c] = -t.force * scene.tws.w[c];
    l.wrench[3 + c] = -t.torque * scene.tws.w[3 + c];
  }
  return {l};
}

PoseOutcome run_pose(const mjModel* m, mjData* d, const Layout& layout, const EvalScene& scene,
                     const TestSettings& t, const std::vector<Load>& loads, const double* grasp,
                     const double* squeeze) {
  PoseOutcome out;
  set_pose(m, d, layout, scene.hand, grasp, squeeze);
  out.penetration = penetration(m, d);
  if (out.penetration > t.max_penetration) {
    out.failure = "penetration";
    return out;
  }
  const bool free = scene.articulation.type == "free";
  const bool press = t.squeeze == "always" ||
                     (t.squeeze == "auto" && (!free || scene.tws.gamma >= kPi - 1e-6));
  const double* target = press ? squeeze : grasp;
  for (const Load& load : loads) {
    set_pose(m, d, layout, scene.hand, grasp, target);
    if (free) std::copy(load.wrench, load.wrench + 6, d->xfrc_applied + 6 * layout.object_body);
    else d->qfrc_applied[layout.object_dof] = load.generalized;
    for (int s = 0; s < t.steps; ++s) mj_step(m, d);
    const double* x = d->qpos + layout.object_qpos;
    double moved = 0, turned = 0;
    bool finite = true;
    for (int i = 0; i < (free ? 7 : 1); ++i) finite = finite && std::isfinite(x[i]);
    if (!finite) {
      out.failure = load.name + " (unstable)";
      return out;
    }
    if (free) {
      moved = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      turned = 2 * std::acos(std::min(1.0, std::abs(x[3]) / std::sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])));
    } else if (scene.articulation.type == "hinge") {
      turned = std::max(0.0, -x[0]);  // only giving way counts; turning further is the task
    } else {
      moved = std::max(0.0, -x[0]);
    }
    out.translation = std::max(out.translation, moved);
    out.rotation = std::max(out.rotation, turned);
    if (moved > t.max_translation || turned > t.max_rotation) {
      out.failure = load.name;
      return out;
    }
  }
  out.success = true;
  return out;
}

}  // namespace

std::vector<ConfigKey> MujocoEvaluator::keys() {
  return {number_key("timestep", 0.004, 1e-5, 0.1, "simulation step (s)"),
          string_key("integrator", "Euler", {"Euler", "implicit", "RK4"},
                     "MuJoCo integrator (Euler treats joint damping implicitly; implicit also the actuators)"),
          int_key("steps", 200, 1, 1000000, "steps of each test, the load acting from the first"),
          number_key("force", 1.0, 0, 1000, "magnitude of test forces (N)"),
          number_key("torque", 0.05, 0, 100, "magnitude of test torques (N m)"),
          number_key("max_translation", 0.02, 0, 10, "a test fails if the object moves more (m)"),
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
  tests_.steps = static_cast<int>(c.integer("steps"));
  tests_.force = c.number("force");
  tests_.torque = c.number("torque");
  tests_.max_translation = c.number("max_translation");
  tests_.max_rotation = c.number("max_rotation_deg") * kPi / 180;
  tests_.max_penetration = c.number("max_penetration");
  tests_.threads = static_cast<int>(c.integer("threads"));
  tests_.squeeze = c.string("squeeze");
}

std::vector<PoseOutcome> MujocoEvaluator::evaluate(const EvalScene& scene, const EvalPoses& poses) const {
  const std::string& type = scene.articulation.type;
  require(type == "free" || type == "hinge" || type == "slide",
          "evaluator.mujoco: articulation must be free, hinge or slide, got \"" + type + "\"");
  const ModelPtr model = load_model(scene_mjcf(scene, scene_, nullptr));
  const Layout layout(model.get(), scene.hand);
  const std::vector<Load> loads = loads_of(scene, tests_);
  const int n = scene.hand.q_size();
  std::vector<PoseOutcome> out(poses.batch);
#pragma omp parallel num_threads(tests_.threads > 0 ? tests_.threads : omp_get_max_threads())
  {
    DataPtr data(mj_makeData(model.get()));
#pragma omp for schedule(dynamic)
    for (std::int64_t b = 0; b < poses.batch; ++b)
      out[b] = run_pose(model.get(), data.get(), layout, scene, tests_, loads, poses.grasp + n * b,
                        poses.squeeze + n * b);
  }
  return out;
}

std::string MujocoEvaluator::export_scene(const EvalScene& scene, const double* q, const double* squeeze) const {
  std::string xml = scene_mjcf(scene, scene_, q);
  const ModelPtr model = load_model(xml);
  const Layout layout(model.get(), scene.hand);
  DataPtr data(mj_makeData(model.get()));
  set_pose(model.get(), data.get(), layout, scene.hand, q, squeeze);
  // A keyframe with the pose, so that MuJoCo's tools open the scene at it.
  const auto numbers = [](const mjtNum* values, int count) {
    std::string out;
    char number[32];
    for (int i = 0; i < count; ++i) {
      std::snprintf(number, sizeof number, "%s%.9g", i ? " " : "", values[i]);
      out += number;
    }
    return out;
  };
  const std::string key = "  <keyframe>\n    <key name=\"grasp\" qpos=\"" + numbers(data->qpos, model->nq) +
                          "\" ctrl=\"" + numbers(data->ctrl, model->nu) + "\"/>\n  </keyframe>\n";
  xml.insert(xml.rfind("</mujoco>"), key);
  return xml;
}

}  // namespace dexwrench::mujoco_eval
