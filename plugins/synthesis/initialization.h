// Initial hand poses: the palm faces the object from a random distance, with rotation
// and translation jitter (as DexGraspNet and BODex start), or from a task-given
// direction and position plus a random perturbation. Seeded.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "dexwrench/kinematics.h"
#include "dexwrench/mesh.h"

namespace dexwrench {

struct InitSpec {
  bool random_direction = true;      // palm direction uniform on the sphere per pose
  double towards[3] = {0, 0, -1};    // else: the direction the palm faces (object frame)
  bool has_position = false;         // palm origin given (else: in front of the object)
  double position[3] = {0, 0, 0};
  double distance[2] = {0.02, 0.06};  // palm distance from the object's extent along the direction, m
  double roll_deg = 180;              // rotation about the palm normal, uniform in [-roll, roll]
  double tilt_deg = 15;               // tilt of the palm normal, uniform in [0, tilt]
  double shift = 0.02;                // translation jitter across the palm normal, m (each axis)
  bool seed_joints = true;            // seed configuration (else all joints 0, clamped)

  // "method": "convex_hull", DexGraspNet's initialization (initializations.py): a point p
  // on the object's convex hull inflated by `inflate`, the hand's approach direction
  // (`approach_deg` from the finger direction towards the palm normal) along the inward
  // direction to the hull, tilted by up to `jitter_deg` in a random azimuth and spun freely
  // about it, the root `distance` behind p; joints drawn from a normal about `joints_mu`
  // with sigma `joint_jitter` x (upper - lower), truncated to the limits.
  bool convex_hull = false;
  double inflate = 0.2;
  double jitter_deg = 30;
  double approach_deg = 60;
  std::vector<double> joints_mu;  // [n]; empty: the seed
  double joint_jitter = 0.1;
};

// Parses a task's "init" block; errors name `where`.
InitSpec parse_init(const nlohmann::json& block, const std::string& where);

// B initial poses q [B][D] around `mesh`.
std::vector<double> initial_poses(const Kinematics& kinematics, const TriangleMesh& mesh,
                                  const InitSpec& spec, std::int64_t batch, std::uint64_t seed);

}  // namespace dexwrench
