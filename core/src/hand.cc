#include "dexwrench/hand.h"

#include <cmath>
#include <set>
#include <sstream>

#include "dexwrench/config.h"
#include "dexwrench/error.h"

namespace dexwrench {
namespace {

std::string quoted(const std::string& name) { return "'" + name + "'"; }

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

bool finite3(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// |R^T R - I| small and det(R) = +1.
bool is_rotation(const std::array<double, 9>& r) {
  for (double value : r) {
    if (!std::isfinite(value)) return false;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double dot = 0;
      for (int k = 0; k < 3; ++k) dot += r[3 * k + i] * r[3 * k + j];
      if (std::abs(dot - (i == j ? 1.0 : 0.0)) > 1e-6) return false;
    }
  }
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  return det > 0;
}

void require_link(const HandModel& model, int link, const std::string& where) {
  require(link >= 0 && link < static_cast<int>(model.links.size()),
          where + ": link index " + std::to_string(link) + " out of range [0, " +
              std::to_string(model.links.size()) + ")");
}

template <class Item>
void require_unique_names(const std::vector<Item>& items, const std::string& where,
                          const std::string& what) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < items.size(); ++i) {
    require(!items[i].name.empty(), index_path(where, i) + ": empty " + what + " name");
    require(seen.insert(items[i].name).second,
            index_path(where, i) + ": " + what + " " + quoted(items[i].name) + " appears twice");
  }
}

void check_joint(const HandModel& model, std::size_t j, const std::string& where) {
  const HandJoint& joint = model.joints[j];
  const std::string at = index_path(child_path(where, "joints"), j) + " (" + joint.name + ")";
  // Tree order: joint j moves link j + 1 and hangs from an earlier link.
  require(joint.child_link == static_cast<int>(j) + 1, at + ": child link must be " +
                                                           std::to_string(j + 1) + ", got " +
                                                           std::to_string(joint.child_link));
  require(
      joint.parent_link >= 0 && joint.parent_link <= static_cast<int>(j),
      at + ": parent link must come before the child, got " + std::to_string(joint.parent_link));
  require(model.links[j + 1].parent_joint == static_cast<int>(j),
          at + ": links[" + std::to_string(j + 1) + "].parent_joint must be " + std::to_string(j));
  require(is_rotation(joint.origin.rotation) && finite3(joint.origin.translation),
          at + ": origin is not a finite rigid transform");
  // Motion along or about a unit axis.
  const double length = std::sqrt(joint.axis[0] * joint.axis[0] + joint.axis[1] * joint.axis[1] +
                                  joint.axis[2] * joint.axis[2]);
  require(finite3(joint.axis) && std::abs(length - 1) < 1e-9, at + ": axis must be a unit vector");
  require(std::isfinite(joint.offset), at + ": offset must be finite");
  require(joint.type != JointType::kFixed || (joint.terms.empty() && joint.offset == 0),
          at + ": a fixed joint takes no value rule");
  for (std::size_t t = 0; t < joint.terms.size(); ++t) {
    const JointTerm& term = joint.terms[t];
    require(term.dof >= 0 && term.dof < model.dof_count(),
            at + ": terms[" + std::to_string(t) + "]: dof " + std::to_string(term.dof) +
                " out of range [0, " + std::to_string(model.dof_count()) + ")");
    require(std::isfinite(term.coefficient),
            at + ": terms[" + std::to_string(t) + "]: coefficient must be finite");
  }
}

}  // namespace

const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "?";
}

void check_hand(const HandModel& model, const std::string& where) {
  // The tree: a root link and one joint per further link.
  require(!model.links.empty(), where + ": the hand has no links");
  require(model.links[0].parent_joint == -1,
          where + ": links[0] must be the root (parent_joint -1)");
  require(model.joints.size() + 1 == model.links.size(),
          where + ": expected " + std::to_string(model.links.size() - 1) + " joints for " +
              std::to_string(model.links.size()) + " links, got " +
              std::to_string(model.joints.size()));
  require_unique_names(model.links, child_path(where, "links"), "link");
  require_unique_names(model.joints, child_path(where, "joints"), "joint");
  for (std::size_t j = 0; j < model.joints.size(); ++j) check_joint(model, j, where);

  // The optimized joints, their limits and seed.
  require_unique_names(model.dofs, child_path(where, "dofs"), "dof");
  for (std::size_t d = 0; d < model.dofs.size(); ++d) {
    const HandDof& dof = model.dofs[d];
    const std::string at = index_path(child_path(where, "dofs"), d) + " (" + dof.name + ")";
    require(dof.joint >= 0 && dof.joint < static_cast<int>(model.joints.size()),
            at + ": joint index " + std::to_string(dof.joint) + " out of range");
    require(!std::isnan(dof.lower) && !std::isnan(dof.upper) && dof.lower <= dof.upper,
            at + ": limits must satisfy lower <= upper, got [" + number(dof.lower) + ", " +
                number(dof.upper) + "]");
  }
  require(model.seed.size() == model.dofs.size(),
          child_path(where, "seed") + ": expected " + std::to_string(model.dofs.size()) +
              " values, got " + std::to_string(model.seed.size()));
  for (std::size_t d = 0; d < model.seed.size(); ++d) {
    const HandDof& dof = model.dofs[d];
    require(std::isfinite(model.seed[d]) && model.seed[d] >= dof.lower - 1e-9 &&
                model.seed[d] <= dof.upper + 1e-9,
            index_path(child_path(where, "seed"), d) + ": " + number(model.seed[d]) +
                " is outside the limits of " + dof.name + " [" + number(dof.lower) + ", " +
                number(dof.upper) + "]");
  }
  std::vector<int> group_of(model.dofs.size(), -1);
  for (std::size_t g = 0; g < model.dof_groups.size(); ++g) {
    const std::string at = index_path(child_path(where, "dof_groups"), g);
    for (int d : model.dof_groups[g].dofs) {
      require(d >= 0 && d < model.dof_count(), at + ": dof " + std::to_string(d) + " out of range");
      require(group_of[d] < 0, at + ": dof " + model.dofs[d].name + " is already in a group");
      group_of[d] = static_cast<int>(g);
    }
  }
  for (std::size_t d = 0; d < group_of.size() && !model.dof_groups.empty(); ++d) {
    require(group_of[d] >= 0,
            child_path(where, "dof_groups") + ": dof " + model.dofs[d].name + " is in no group");
  }

  // Spheres, fingers and the palm frame.
  for (std::size_t s = 0; s < model.spheres.size(); ++s) {
    const CollisionSphere& sphere = model.spheres[s];
    const std::string at = index_path(child_path(where, "spheres"), s);
    require_link(model, sphere.link, at);
    require(finite3(sphere.center) && std::isfinite(sphere.radius) && sphere.radius > 0,
            at + ": needs a finite centre and a radius > 0, got " + number(sphere.radius));
  }
  require_unique_names(model.fingers, child_path(where, "fingers"), "finger");
  for (std::size_t f = 0; f < model.fingers.size(); ++f) {
    const HandFinger& finger = model.fingers[f];
    const std::string at = index_path(child_path(where, "fingers"), f) + " (" + finger.name + ")";
    require_link(model, finger.link, at);
    require(finite3(finger.center) && std::isfinite(finger.radius) && finger.radius >= 0,
            at + ": needs a finite centre and a radius >= 0");
  }
  require_link(model, model.palm.link, child_path(where, "palm"));
  require(is_rotation(model.palm.pose.rotation) && finite3(model.palm.pose.translation),
          child_path(where, "palm") +
              ": the axes (normal, thumb, finger) must be orthonormal and right-handed");

  // Self-collision data.
  for (std::size_t p = 0; p < model.ignore_pairs.size(); ++p) {
    const auto& pair = model.ignore_pairs[p];
    const std::string at = index_path(child_path(where, "ignore_pairs"), p);
    require_link(model, pair[0], at);
    require_link(model, pair[1], at);
    require(pair[0] < pair[1], at + ": expected two different links, smaller index first");
  }
  require(model.self_collision_buffer.size() == model.links.size(),
          child_path(where, "self_collision_buffer") + ": expected one value per link (" +
              std::to_string(model.links.size()) + "), got " +
              std::to_string(model.self_collision_buffer.size()));
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const double buffer = model.self_collision_buffer[l];
    require(std::isfinite(buffer) && buffer >= 0,
            child_path(where, "self_collision_buffer") + ": " + model.links[l].name +
                ": expected a number >= 0, got " + number(buffer));
  }
}

int find_link(const HandModel& model, const std::string& name, const std::string& where) {
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    if (model.links[i].name == name) return static_cast<int>(i);
  }
  throw Error(where + ": unknown link " + quoted(name) + " for " + model.name);
}

int find_dof(const HandModel& model, const std::string& name, const std::string& where) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < model.dofs.size(); ++i) {
    if (model.dofs[i].name == name) return static_cast<int>(i);
    names.push_back(model.dofs[i].name);
  }
  throw Error(where + ": unknown joint " + quoted(name) + " for " + model.name + " (expected " +
              join(names) + ")");
}

int find_finger(const HandModel& model, const std::string& name, const std::string& where) {
  for (std::size_t i = 0; i < model.fingers.size(); ++i) {
    if (model.fingers[i].name == name) return static_cast<int>(i);
  }
  throw Error(where + ": unknown finger " + quoted(name) + " for " + model.name + " (expected " +
              join(finger_names(model)) + ")");
}

std::vector<int> find_fingers(const HandModel& model, const std::vector<std::string>& names,
                              const std::string& where) {
  std::vector<int> indices;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int finger = find_finger(model, names[i], index_path(where, i));
    for (int earlier : indices) {
      require(earlier != finger,
              index_path(where, i) + ": finger " + quoted(names[i]) + " is listed twice");
    }
    indices.push_back(finger);
  }
  return indices;
}

std::vector<std::string> finger_names(const HandModel& model) {
  std::vector<std::string> names;
  for (const HandFinger& finger : model.fingers) names.push_back(finger.name);
  return names;
}

std::vector<double> seed_pose(const HandModel& model) {
  std::vector<double> q(model.q_size(), 0.0);
  q[3] = 1.0;  // identity quaternion, w first
  for (int d = 0; d < model.dof_count() && d < static_cast<int>(model.seed.size()); ++d) {
    q[7 + d] = model.seed[d];
  }
  return q;
}

}  // namespace dexwrench
