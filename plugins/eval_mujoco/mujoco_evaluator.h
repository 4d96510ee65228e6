// evaluator.mujoco: each pose in MuJoCo 2.2.2. The hand root is a mocap body at the
// pose; the joints start at the grasp pose and position actuators drive them to the
// squeeze pose, so the fingers press; from the first step the test load acts on the
// object: for a force-closure task (gamma = 180 deg) each of six forces +-x, +-y, +-z
// in turn, else the opposite of w_t (force and torque parts scaled by `force` and
// `torque`); on a hinge or slide, a resisting torque or force about / along its axis.
// (A free object under a one-sided task is held at the grasp pose instead: its load, not
// a squeeze, presses it onto the fingers; key `squeeze`.)
// After `steps` steps the pose has failed a test if the object moved more than
// `max_translation` or turned more than `max_rotation_deg` (on a joint: against the task).
#pragma once

#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/evaluator.h"
#include "mjcf_scene.h"

namespace dexwrench::mujoco_eval {

struct TestSettings {
  int steps = 200;
  double force = 1.0;    // N
  double torque = 0.05;  // N m
  double max_translation = 0.02;
  double max_rotation = 0.2618;  // rad (15 deg)
  double max_penetration = 0.01;
  int threads = 0;  // 0: OpenMP's default
  // "auto": squeeze for force closure and on joints, hold the grasp pose for a free object
  // under a one-sided task (a lifted bag: pressing harder only pushes it away); or "always", "never".
  std::string squeeze = "auto";
};

class MujocoEvaluator final : public Evaluator {
 public:
  static std::vector<ConfigKey> keys();
  explicit MujocoEvaluator(const Config& config);
  MujocoEvaluator(SceneSettings scene, TestSettings tests) : scene_(scene), tests_(tests) {}

  std::vector<PoseOutcome> evaluate(const EvalScene& scene, const EvalPoses& poses) const override;
  std::string export_scene(const EvalScene& scene, const double* q, const double* squeeze) const override;

 private:
  SceneSettings scene_;
  TestSettings tests_;
};

}  // namespace dexwrench::mujoco_eval
