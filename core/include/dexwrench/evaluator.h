// Physics evaluation of synthesized poses: plugin kind "evaluator" (`evaluator.mujoco`).
//
// The hand root is held at the pose, the fingers close from the pregrasp pose through the
// grasp pose to the squeeze pose so that they press, and the task's external wrench (the
// opposite of w_t; for a force-closure task six forces in turn) acts on the object. A pose
// succeeds if the object stays put, or, on a hinge or slide, does not give way against the
// task. An evaluator's export of a pose is the scene it simulates, so that other tools
// reproduce its verdict.
//
//   auto evaluator = registry.create<Evaluator>({{"type", "evaluator.mujoco"}}, "pipeline.json: evaluator");
//   std::vector<PoseOutcome> out = evaluator->evaluate(scene, poses);
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/contact_model.h"
#include "dexwrench/hand.h"
#include "dexwrench/mesh.h"
#include "dexwrench/task.h"

namespace dexwrench {

// How the object may move. "free": a free body; "hinge" / "slide": one joint along
// `axis` through `anchor` (object frame), the task moving it towards +axis.
struct Articulation {
  std::string type = "free";
  std::array<double, 3> axis = {0, 0, 1};
  std::array<double, 3> anchor = {0, 0, 0};
};

struct EvalScene {
  const HandModel& hand;
  const TriangleMesh& object;
  TaskWrenchSpace tws;
  Friction friction;
  Articulation articulation;
};

// Poses in the q layout of hand.h, [batch][7 + n] each.
struct EvalPoses {
  const double* pregrasp = nullptr;
  const double* grasp = nullptr;
  const double* squeeze = nullptr;
  std::int64_t batch = 0;
};

struct PoseOutcome {
  bool success = false;
  double translation = 0;  // largest object displacement over the tests (m; along the joint for a slide)
  double rotation = 0;     // largest object rotation over the tests (rad)
  double penetration = 0;  // deepest hand-object penetration at the grasp pose (m)
  // Empty on success, else the failure class: "penetration" (pre-check), "unstable" (the
  // simulation blew up), "grip" (the object was lost while the hand closed, before any
  // load), or the name of the load that moved it ("force -z", "task wrench", ...).
  std::string failure;
  std::string log;  // the engine's warnings during this pose, if any
};

class Evaluator {
 public:
  static constexpr const char* kKind = "evaluator";
  virtual ~Evaluator() = default;
  // One outcome per pose. Throws Error if the scene cannot be built.
  virtual std::vector<PoseOutcome> evaluate(const EvalScene& scene, const EvalPoses& poses) const = 0;
  // The scene of one pose (poses.batch == 1) in the engine's own format, for its tools
  // (MJCF for MuJoCo): exactly the scene `evaluate` simulates for that pose.
  virtual std::string export_scene(const EvalScene& scene, const EvalPoses& pose) const = 0;
};

}  // namespace dexwrench
