// evaluator.mujoco: each pose in MuJoCo 2.2.2, under one of three protocols.
//
// - "community" (the default for force-closure tasks, gamma = 180 deg): the benchmark of
//   the paper's authors (DexGraspBench). The hand root is a free body welded to a mocap
//   body at the pose; the fingers start at the pregrasp pose, are driven to the grasp pose
//   (100 steps) and then to the squeeze pose (100 steps); then each of six forces
//   +-x, +-y, +-z of 10 m N acts on the object for 500 steps, from the same settled state;
//   the pose fails at the first direction that moves the object 5 cm or turns it 15 deg.
// - "settled" (the default for task-oriented tasks): the same closing phases, then the
//   task's load: the opposite of w_t on a free object, a resisting torque / force on a
//   hinge / slide (only giving way against the task counts there).
// - "immediate": the load acts from the first step while the joints start at the grasp
//   pose (no closing phases; root held by the mocap body itself): stricter, the protocol of
//   the first Tables III and IV.
// Object motion is measured from its rest pose, so a grip that throws the object before
// any load fails ("grip"). A simulation that blows up (MuJoCo's bad qpos / qvel / qacc
// warnings, after which it resets the state) fails ("unstable"), whatever it did after.
#pragma once

#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/evaluator.h"
#include "mjcf_scene.h"

namespace dexwrench::mujoco_eval {

enum class Protocol { kCommunity, kSettled, kImmediate };

struct TestSettings {
  std::string protocol = "auto";  // auto: community for force closure, else settled
  int steps = 0;                  // load steps; 0: 500 (community), 200 (otherwise)
  int phase_steps = 100;          // steps of each closing phase (pregrasp -> grasp -> squeeze)
  int check_every = 50;           // steps between the checks that end a failing load early
  double force = 0;               // N; 0: 10 x the object's mass
  double torque = 0.05;           // N m
  double max_translation = 0;     // m; 0: 0.05 (community), 0.02 (otherwise)
  double max_rotation = 0.2618;   // rad (15 deg)
  double max_penetration = 0.01;
  int threads = 0;  // 0: OpenMP's default
  bool cull = true;  // skip hand sphere - object piece pairs that cannot touch (same results, less time)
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
  std::string export_scene(const EvalScene& scene, const EvalPoses& pose) const override;

  // The protocol a scene is evaluated under, and the scene settings it implies.
  Protocol protocol(const EvalScene& scene) const;
  SceneSettings scene_settings(const EvalScene& scene) const;

 private:
  SceneSettings scene_;
  TestSettings tests_;
};

}  // namespace dexwrench::mujoco_eval
