// The MJCF text of an evaluation scene: the hand as a tree of bodies whose root is held
// by a mocap body (welded to it, as the community benchmark does, or the mocap body
// itself), one sphere geom per collision sphere (the geometry the optimizer sees),
// position actuators on the joints of q, and the object as convex mesh pieces on a free,
// hinge or slide joint; fixed pieces sit in the world.
//
// Names: hand joints "hand:<joint>", hand bodies "hand:<link>", the mocap body
// "hand:mocap" and the root's free joint "hand:root" (welded root only), the object body
// "object" (the last body), its joint "object:joint", actuators "act:<dof>".
#pragma once

#include <string>

#include "dexwrench/evaluator.h"

namespace dexwrench::mujoco_eval {

struct SceneSettings {
  double timestep = 0.004;
  std::string integrator = "Euler";  // MuJoCo's Euler treats joint damping implicitly
  double impratio = 10;
  int noslip_iterations = 2;
  int condim = 4;
  double mu = 0;            // 0: the task's friction coefficient
  double torsional = 0.02;  // torsional friction (condim >= 4)
  double kp = 5;            // position actuator gain (N m / rad, N / m)
  double force_limit = 2;   // actuator force range (N m, N)
  double joint_damping = 0.05;
  double object_mass = 0.1;  // kg
  double object_damping = 0.0;  // on a hinge or slide
  // The hand root: a free body welded to a mocap body (true; the community benchmark's
  // set-up: contacts can push the hand a little) or the mocap body itself (held exactly).
  bool weld_root = true;
  // Stiff hand contacts (solimp 0.5 0.99 0.0001, solref 0.005 1 on the hand's geoms, as
  // the community benchmark sets them): more force for less penetration.
  bool stiff_hand = true;
};

// `root` [7] (translation, quaternion wxyz) bakes the hand root pose into the mocap body;
// nullptr leaves it at the identity (the evaluator moves it per case).
std::string scene_mjcf(const EvalScene& scene, const SceneSettings& settings, const double* root);

// Rotation matrix (row-major) to a unit quaternion w x y z.
std::array<double, 4> quaternion_of(const std::array<double, 9>& rotation);

}  // namespace dexwrench::mujoco_eval
