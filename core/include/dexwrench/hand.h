// A hand as plain data: its kinematic tree, collision spheres, contact spheres and palm frame.
//
// A loader (plugin kind "hand", e.g. `hand.urdf`) builds a HandModel; `Kinematics`
// (kinematics.h) turns it into link poses, sphere centres and contact points.
//
// Layouts used everywhere in dexwrench:
//   q        [7 + n]  root translation (3), root quaternion w x y z (4), joints (n, `dofs` order)
//   tangent  [6 + n]  translation (3), rotation vector (3), joints (n)
// The root pose is the pose of links[0] in the object frame.
//
//   HandModel hand = registry.create<HandSource>(block, "pipeline.json: hand")->load();
//   std::vector<int> fingers = find_fingers(hand, {"thumb", "index"}, "task.fingers");
//   std::vector<double> q = seed_pose(hand);   // identity root, seed joints
#pragma once

#include <array>
#include <string>
#include <vector>

namespace dexwrench {

// A rigid transform x_parent = rotation * x_child + translation; rotation row-major.
struct Transform3 {
  std::array<double, 9> rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> translation = {0, 0, 0};
};

enum class JointType { kFixed, kRevolute, kPrismatic };

// "fixed", "revolute", "prismatic".
const char* joint_type_name(JointType type);

struct HandLink {
  std::string name;
  int parent_joint = -1;  // -1 for the root; else the joint that moves this link
};

// One entry of a joint's value rule: coefficient * q_joints[dof].
struct JointTerm {
  int dof = 0;
  double coefficient = 1;
};

// A joint of the tree. joints[j] moves links[j + 1], so parents come before children.
struct HandJoint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = 0;
  int child_link = 1;
  Transform3 origin;                       // child frame in the parent frame at value 0
  std::array<double, 3> axis = {0, 0, 1};  // unit, in the child frame
  // The joint's value (angle or offset) = offset + sum of coefficient * q_joints[dof].
  // An ordinary joint has one term {its dof, 1}; a coupled one (Shadow's J1/J2) several;
  // a fixed joint none.
  std::vector<JointTerm> terms;
  double offset = 0;
};

// One optimized joint: an entry of the joint block of q.
struct HandDof {
  std::string name;  // the joint it is named after
  int joint = -1;    // index into HandModel::joints
  double lower = 0;  // limits of the q entry (radians or metres)
  double upper = 0;
};

// A named set of dofs (e.g. one finger), for optimizers that normalize gradients per group.
struct DofGroup {
  std::string name;
  std::vector<int> dofs;
};

struct CollisionSphere {
  int link = 0;
  std::array<double, 3> center = {0, 0, 0};  // link frame, metres
  double radius = 0;
};

// The sphere whose centre is a finger's contact point x_rest (fixed on the link).
struct HandFinger {
  std::string name;  // user-facing: "thumb", "index", "middle", "ring", "little"
  int link = 0;
  std::array<double, 3> center = {0, 0, 0};  // link frame
  double radius = 0;
};

// The palm frame on a link: the columns of pose.rotation are the palm normal (towards
// where the fingers close), the thumb direction and the finger direction, in the link frame;
// pose.translation is its origin (about the root of the middle finger).
struct PalmFrame {
  int link = 0;
  Transform3 pose;
};

struct HandModel {
  std::string name;                  // "allegro"
  std::string source;                // the file it was read from, for messages
  std::vector<HandLink> links;       // links[0] is the root link
  std::vector<HandJoint> joints;     // joints[j] moves links[j + 1]
  std::vector<HandDof> dofs;         // q order
  std::vector<double> seed;          // [n] seed joint values
  std::vector<DofGroup> dof_groups;  // cover every dof once (default: one group of all)
  std::vector<CollisionSphere> spheres;
  std::vector<HandFinger> fingers;
  PalmFrame palm;
  std::vector<std::array<int, 2>> ignore_pairs;  // link pairs left out of self-collision, a < b
  std::vector<double> self_collision_buffer;     // [links] added to sphere radii for self-collision
  std::string provenance;

  int dof_count() const { return static_cast<int>(dofs.size()); }
  int q_size() const { return 7 + dof_count(); }
  int tangent_size() const { return 6 + dof_count(); }
};

// Throws Error("WHERE: ...") unless the model is consistent: tree order, unit axes,
// orthonormal rotations, rules naming existing dofs, limits lower <= upper, seed inside the
// limits, positive radii, unique names, indices in range, a proper palm frame.
void check_hand(const HandModel& model, const std::string& where);

// Lookups; errors start with `where` and list the valid names, e.g.
// "task.fingers[2]: unknown finger 'pinky' for allegro (expected thumb, index, middle, ring)".
int find_link(const HandModel& model, const std::string& name, const std::string& where);
int find_dof(const HandModel& model, const std::string& name, const std::string& where);
int find_finger(const HandModel& model, const std::string& name, const std::string& where);
// Indices of several fingers; item i is reported as "where[i]"; duplicates are refused.
std::vector<int> find_fingers(const HandModel& model, const std::vector<std::string>& names,
                              const std::string& where);
std::vector<std::string> finger_names(const HandModel& model);

// q with the identity root pose at the origin and the seed joints.
std::vector<double> seed_pose(const HandModel& model);

}  // namespace dexwrench
