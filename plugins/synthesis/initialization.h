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
};

// Parses a task's "init" block; errors name `where`.
InitSpec parse_init(const nlohmann::json& block, const std::string& where);

// B initial poses q [B][D] around `mesh`.
std::vector<double> initial_poses(const Kinematics& kinematics, const TriangleMesh& mesh,
                                  const InitSpec& spec, std::int64_t batch, std::uint64_t seed);

}  // namespace dexwrench
