#include "hand_urdf.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dexwrench/error.h"
#include "dexwrench/pipeline.h"

namespace dexwrench::hands {
namespace {

using Json = nlohmann::ordered_json;  // keeps the file's order of spheres and fingers
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- small JSON readers that name the JSON path in their errors ---------------------

std::string type_of(const Json& j) { return j.type_name(); }

const Json* find_key(const Json& object, const std::string& key) {
  const auto found = object.find(key);
  return found == object.end() ? nullptr : &*found;
}

const Json& need_key(const Json& object, const std::string& key, const std::string& where) {
  const Json* found = find_key(object, key);
  require(found != nullptr, child_path(where, key) + ": missing required key");
  return *found;
}

void need_object(const Json& j, const std::string& at) {
  require(j.is_object(), at + ": expected an object, got " + type_of(j));
}

void only_keys(const Json& object, const std::vector<std::string>& known,
               const std::string& where) {
  for (const auto& item : object.items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    std::string expected;
    for (const std::string& key : known) expected += (expected.empty() ? "" : ", ") + key;
    throw Error(child_path(where, item.key()) + ": unknown key (expected one of: " + expected +
                ")");
  }
}

std::string get_string(const Json& j, const std::string& at) {
  require(j.is_string(), at + ": expected a string, got " + type_of(j));
  return j.get<std::string>();
}

double get_number(const Json& j, const std::string& at) {
  require(j.is_number(), at + ": expected a number, got " + type_of(j));
  const double value = j.get<double>();
  require(std::isfinite(value), at + ": expected a finite number");
  return value;
}

std::vector<double> get_numbers(const Json& j, std::size_t count, const std::string& at) {
  require(j.is_array() && j.size() == count,
          at + ": expected an array of " + std::to_string(count) + " numbers, got " +
              (j.is_array() ? "an array of " + std::to_string(j.size()) : type_of(j)));
  std::vector<double> values;
  for (std::size_t i = 0; i < count; ++i) values.push_back(get_number(j[i], index_path(at, i)));
  return values;
}

std::array<double, 3> get_vec3(const Json& j, const std::string& at) {
  const std::vector<double> v = get_numbers(j, 3, at);
  return {v[0], v[1], v[2]};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in) && !std::filesystem::is_directory(path),
          path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Json parse_sidecar(const std::string& text, const std::string& path) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error&) {
    parse_json_text(text, path);  // the core parser reports line and column
    throw Error(path + ": malformed JSON");
  }
}

// ---- URDF -----------------------------------------------------------------------------

// Collects urdfdom's error log (it reports problems there and returns null).
class CaptureLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

std::string element(const char* kind, const std::string& name) {
  return std::string("<") + kind + " name='" + name + "'>";
}

// urdfdom's XML errors carry no position; TinyXML (which urdfdom parses with) has one.
std::string xml_error_position(const std::string& text) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (!doc.Error()) return "";
  if (doc.ErrorRow() <= 0) return doc.ErrorDesc();
  // A truncated file: TinyXML says only that an element is unfinished, on the last line.
  int lines = 1;
  for (char c : text) lines += c == '\n';
  const bool last = doc.ErrorRow() >= lines - (text.empty() || text.back() == '\n' ? 1 : 0);
  return "line " + std::to_string(doc.ErrorRow()) + ", column " + std::to_string(doc.ErrorCol()) + ": " +
         doc.ErrorDesc() + (last ? " (at the end of the file: is it truncated?)" : "");
}

// The line of <kind name='name'> in the URDF, for messages ("" when not found).
std::string xml_line_of(const std::string& text, const char* kind, const std::string& name) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  const TiXmlElement* robot = doc.RootElement();
  for (const TiXmlElement* e = robot ? robot->FirstChildElement(kind) : nullptr; e; e = e->NextSiblingElement(kind)) {
    const char* n = e->Attribute("name");
    if (n && name == n) return "line " + std::to_string(e->Row()) + ": ";
  }
  return "";
}

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& text, const std::string& path) {
  // The log handler is global: one parse at a time.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CaptureLog capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    capture.messages += e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (model == nullptr) {
    const std::string position = xml_error_position(text);
    // An XML error has a position; a URDF error (a joint without limits) only urdfdom's words.
    const std::string& what = position.empty() ? capture.messages : position;
    throw Error(path + ": not a valid URDF" + (what.empty() ? "" : ": " + what));
  }
  // urdfdom lets a link be the child of two joints (the last one wins); the tree
  // walk would then meet it twice and blame the sidecar for what is the URDF's fault.
  std::map<std::string, std::string> parent_joint;
  for (const auto& [name, joint] : model->joints_) {
    const auto [it, first] = parent_joint.emplace(joint->child_link_name, name);
    if (!first)
      throw Error(path + ": " + xml_line_of(text, "joint", name) + element("joint", name) + ": link '" +
                  joint->child_link_name + "' already has a parent joint '" + it->second +
                  "'; a hand is a tree, each link the child of one joint");
  }
  return model;
}

// Rotation of urdfdom's quaternion, row-major.
std::array<double, 9> rotation_of(const urdf::Rotation& q) {
  double x, y, z, w;
  q.getQuaternion(x, y, z, w);
  const double n2 = x * x + y * y + z * z + w * w;
  const double s = n2 > 0 ? 2.0 / n2 : 0.0;
  return {1 - s * (y * y + z * z), s * (x * y - w * z),     s * (x * z + w * y),
          s * (x * y + w * z),     1 - s * (x * x + z * z), s * (y * z - w * x),
          s * (x * z - w * y),     s * (y * z + w * x),     1 - s * (x * x + y * y)};
}

// The tree below the root link, in depth-first order; siblings are ordered by the first
// optimized joint in their subtree (then by name), so links follow the q order.
struct Tree {
  std::vector<urdf::LinkConstSharedPtr> links;
  std::vector<urdf::JointConstSharedPtr> joints;  // joints[j] moves links[j + 1]
  std::map<std::string, int> link_index, joint_index;
};

Tree collect_tree(const urdf::ModelInterface& urdf, const urdf::LinkConstSharedPtr& root,
                  const std::map<std::string, int>& q_order) {
  std::map<std::string, int> first_dof;  // joint name -> smallest q index in its subtree
  std::function<int(const urdf::JointConstSharedPtr&)> first_of =
      [&](const urdf::JointConstSharedPtr& joint) {
        const auto known = first_dof.find(joint->name);
        if (known != first_dof.end()) return known->second;
        int best = std::numeric_limits<int>::max();
        const auto own = q_order.find(joint->name);
        if (own != q_order.end()) best = own->second;
        const urdf::LinkConstSharedPtr child = urdf.getLink(joint->child_link_name);
        for (const auto& next : child->child_joints) best = std::min(best, first_of(next));
        first_dof[joint->name] = best;
        return best;
      };

  Tree tree;
  std::function<void(const urdf::LinkConstSharedPtr&)> visit =
      [&](const urdf::LinkConstSharedPtr& link) {
        tree.link_index[link->name] = static_cast<int>(tree.links.size());
        tree.links.push_back(link);
        std::vector<urdf::JointConstSharedPtr> children(link->child_joints.begin(),
                                                        link->child_joints.end());
        std::sort(children.begin(), children.end(), [&](const auto& a, const auto& b) {
          const int fa = first_of(a), fb = first_of(b);
          return fa != fb ? fa < fb : a->name < b->name;
        });
        for (const auto& joint : children) {
          tree.joint_index[joint->name] = static_cast<int>(tree.joints.size());
          tree.joints.push_back(joint);
          visit(urdf.getLink(joint->child_link_name));
        }
      };
  visit(root);
  return tree;
}

// ---- the sidecar, key by key ------------------------------------------------------------

class Builder {
 public:
  Builder(const std::string& path, const Json& sidecar)
      : path_(path), where_(path + ":"), json_(sidecar) {}

  HandModel build() {
    need_object(json_, path_);
    only_keys(json_,
              {"name", "urdf", "root_link", "joints", "seed", "couplings", "dof_groups", "fingers",
               "palm", "self_collision", "collision_spheres", "provenance", "comment"},
              where_);
    model_.source = path_;
    model_.name = find_key(json_, "name") ? get_string(json_["name"], at("name"))
                                          : std::filesystem::path(path_).stem().string();
    if (const Json* provenance = find_key(json_, "provenance")) {
      model_.provenance = get_string(*provenance, at("provenance"));
    }
    read_urdf();
    read_tree();
    read_dofs_and_rules();
    read_seed_and_groups();
    read_spheres();
    read_fingers();
    read_palm();
    read_self_collision();
    check_hand(model_, path_);
    return model_;
  }

 private:
  std::string at(const std::string& key) const { return child_path(where_, key); }

  void read_urdf() {
    const std::string file = get_string(need_key(json_, "urdf", where_), at("urdf"));
    urdf_path_ = resolve_path(std::filesystem::path(path_).parent_path().string(), file);
    urdf_name_ = std::filesystem::path(urdf_path_).filename().string();
    std::string text;
    try {
      text = read_text(urdf_path_);
    } catch (const Error& e) {
      throw Error(at("urdf") + ": " + e.what());
    }
    urdf_ = parse_urdf(text, urdf_path_);
  }

  // A link of the kept tree by name, with "no such link" and "not below the root" errors.
  int link(const std::string& name, const std::string& at_key) const {
    const auto found = tree_.link_index.find(name);
    if (found != tree_.link_index.end()) return found->second;
    require(urdf_->getLink(name) != nullptr, at_key + ": no link '" + name + "' in " + urdf_name_);
    throw Error(at_key + ": link '" + name + "' is not below the root link '" +
                tree_.links[0]->name + "'");
  }

  int dof(const std::string& name, const std::string& at_key) const {
    const auto found = q_order_.find(name);
    require(found != q_order_.end(),
            at_key + ": '" + name + "' is not one of the optimized joints");
    return found->second;
  }

  void read_tree() {
    // The optimized joints first: their order sorts the tree.
    const Json& joints = need_key(json_, "joints", where_);
    require(joints.is_array(),
            at("joints") + ": expected an array of joint names, got " + type_of(joints));
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const std::string name = get_string(joints[i], index_path(at("joints"), i));
      require(q_order_.emplace(name, static_cast<int>(i)).second,
              index_path(at("joints"), i) + ": joint '" + name + "' is listed twice");
      dof_names_.push_back(name);
    }
    const std::string root = get_string(need_key(json_, "root_link", where_), at("root_link"));
    const urdf::LinkConstSharedPtr root_link = urdf_->getLink(root);
    require(root_link != nullptr, at("root_link") + ": no link '" + root + "' in " + urdf_name_);
    tree_ = collect_tree(*urdf_, root_link, q_order_);

    // Links and joints as plain data.
    for (std::size_t l = 0; l < tree_.links.size(); ++l) {
      model_.links.push_back({tree_.links[l]->name, static_cast<int>(l) - 1});
    }
    for (std::size_t j = 0; j < tree_.joints.size(); ++j) {
      const urdf::Joint& source = *tree_.joints[j];
      const std::string at_joint = urdf_path_ + ": " + element("joint", source.name);
      HandJoint joint;
      joint.name = source.name;
      joint.parent_link = tree_.link_index.at(source.parent_link_name);
      joint.child_link = static_cast<int>(j) + 1;
      switch (source.type) {
        case urdf::Joint::FIXED:
          joint.type = JointType::kFixed;
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          joint.type = JointType::kRevolute;
          break;
        case urdf::Joint::PRISMATIC:
          joint.type = JointType::kPrismatic;
          break;
        default:
          throw Error(
              at_joint +
              ": joint type not supported (expected fixed, revolute, continuous or prismatic)");
      }
      const urdf::Pose& origin = source.parent_to_joint_origin_transform;
      joint.origin.rotation = rotation_of(origin.rotation);
      joint.origin.translation = {origin.position.x, origin.position.y, origin.position.z};
      if (joint.type != JointType::kFixed) {
        const double length =
            std::sqrt(source.axis.x * source.axis.x + source.axis.y * source.axis.y +
                      source.axis.z * source.axis.z);
        require(std::isfinite(length) && length > 1e-12, at_joint + ": axis must not be zero");
        joint.axis = {source.axis.x / length, source.axis.y / length, source.axis.z / length};
      }
      model_.joints.push_back(joint);
    }
  }

  void read_dofs_and_rules() {
    // Each optimized joint: a moving joint of the kept tree; its limits bound the q entry.
    for (std::size_t d = 0; d < dof_names_.size(); ++d) {
      const std::string& name = dof_names_[d];
      const std::string at_item = index_path(at("joints"), d);
      const auto found = tree_.joint_index.find(name);
      if (found == tree_.joint_index.end()) {
        require(urdf_->getJoint(name) != nullptr,
                at_item + ": no joint '" + name + "' in " + urdf_name_);
        throw Error(at_item + ": joint '" + name + "' is not below the root link '" +
                    model_.links[0].name + "'");
      }
      const urdf::Joint& source = *tree_.joints[found->second];
      require(model_.joints[found->second].type != JointType::kFixed,
              at_item + ": joint '" + name + "' is fixed in " + urdf_name_);
      HandDof dof{name, found->second, -kInf, kInf};
      if (source.type != urdf::Joint::CONTINUOUS) {
        require(source.limits != nullptr,
                urdf_path_ + ": " + element("joint", name) + ": missing <limit>");
        dof.lower = source.limits->lower;
        dof.upper = source.limits->upper;
        require(dof.lower <= dof.upper, urdf_path_ + ": " + element("joint", name) +
                                            ": <limit> lower must not exceed upper");
      }
      model_.dofs.push_back(dof);
    }

    // Coupling rules: value(joint) = offset + sum coefficient * q[dof].
    std::set<std::string> ruled;
    if (const Json* couplings = find_key(json_, "couplings")) {
      require(couplings->is_array(),
              at("couplings") + ": expected an array, got " + type_of(*couplings));
      for (std::size_t i = 0; i < couplings->size(); ++i) {
        const Json& rule = (*couplings)[i];
        const std::string at_rule = index_path(at("couplings"), i);
        need_object(rule, at_rule);
        only_keys(rule, {"joint", "terms", "offset"}, at_rule);
        const std::string name =
            get_string(need_key(rule, "joint", at_rule), child_path(at_rule, "joint"));
        const auto found = tree_.joint_index.find(name);
        require(found != tree_.joint_index.end(), child_path(at_rule, "joint") + ": no joint '" +
                                                      name + "' below the root link in " +
                                                      urdf_name_);
        HandJoint& joint = model_.joints[found->second];
        require(joint.type != JointType::kFixed,
                child_path(at_rule, "joint") + ": joint '" + name + "' is fixed");
        require(ruled.insert(name).second,
                child_path(at_rule, "joint") + ": joint '" + name + "' has two rules");
        const Json& terms = need_key(rule, "terms", at_rule);
        need_object(terms, child_path(at_rule, "terms"));
        for (const auto& term : terms.items()) {
          const std::string at_term = child_path(child_path(at_rule, "terms"), term.key());
          joint.terms.push_back({dof(term.key(), at_term), get_number(term.value(), at_term)});
        }
        if (const Json* offset = find_key(rule, "offset"))
          joint.offset = get_number(*offset, child_path(at_rule, "offset"));
      }
    }

    // Every other moving joint: its own q entry, or the URDF's <mimic>.
    for (std::size_t j = 0; j < model_.joints.size(); ++j) {
      HandJoint& joint = model_.joints[j];
      if (joint.type == JointType::kFixed || ruled.count(joint.name)) continue;
      const auto own = q_order_.find(joint.name);
      if (own != q_order_.end()) {
        joint.terms = {{own->second, 1.0}};
        continue;
      }
      const urdf::JointMimicSharedPtr& mimic = tree_.joints[j]->mimic;
      if (mimic && q_order_.count(mimic->joint_name)) {
        joint.terms = {{q_order_.at(mimic->joint_name), mimic->multiplier}};
        joint.offset = mimic->offset;
        continue;
      }
      throw Error(urdf_path_ + ": " + element("joint", joint.name) +
                  ": the joint moves but is driven by nothing: list it in " + at("joints") +
                  " or give it a rule in " + at("couplings"));
    }
  }

  void read_seed_and_groups() {
    // Seed: given, or 0 moved into the limits.
    const int n = static_cast<int>(model_.dofs.size());
    if (const Json* seed = find_key(json_, "seed")) {
      model_.seed = get_numbers(*seed, n, at("seed"));
    } else {
      for (const HandDof& dof : model_.dofs)
        model_.seed.push_back(std::clamp(0.0, dof.lower, dof.upper));
    }

    // Gradient groups: given, or one group of all joints.
    if (const Json* groups = find_key(json_, "dof_groups")) {
      need_object(*groups, at("dof_groups"));
      for (const auto& group : groups->items()) {
        const std::string at_group = child_path(at("dof_groups"), group.key());
        require(group.value().is_array(), at_group + ": expected an array of joint names");
        DofGroup out{group.key(), {}};
        for (std::size_t i = 0; i < group.value().size(); ++i) {
          const std::string at_item = index_path(at_group, i);
          out.dofs.push_back(dof(get_string(group.value()[i], at_item), at_item));
        }
        model_.dof_groups.push_back(out);
      }
    } else if (n > 0) {
      DofGroup all{"joints", {}};
      for (int d = 0; d < n; ++d) all.dofs.push_back(d);
      model_.dof_groups.push_back(all);
    }
  }

  void read_spheres() {
    // {"link": [[x, y, z, r], ...], ...} in file order.
    const Json* spheres = find_key(json_, "collision_spheres");
    if (!spheres) return;
    need_object(*spheres, at("collision_spheres"));
    for (const auto& entry : spheres->items()) {
      const std::string at_link = child_path(at("collision_spheres"), entry.key());
      const int index = link(entry.key(), at_link);
      require(entry.value().is_array(), at_link + ": expected an array of [x, y, z, radius]");
      for (std::size_t i = 0; i < entry.value().size(); ++i) {
        const std::string at_item = index_path(at_link, i);
        const std::vector<double> v = get_numbers(entry.value()[i], 4, at_item);
        require(v[3] > 0, at_item + ": radius must be > 0, got " + std::to_string(v[3]));
        model_.spheres.push_back({index, {v[0], v[1], v[2]}, v[3]});
      }
    }
  }

  void read_fingers() {
    const Json& fingers = need_key(json_, "fingers", where_);
    need_object(fingers, at("fingers"));
    require(!fingers.empty(), at("fingers") + ": name at least one finger");
    for (const auto& entry : fingers.items()) {
      const std::string at_finger = child_path(at("fingers"), entry.key());
      need_object(entry.value(), at_finger);
      only_keys(entry.value(), {"link", "center", "radius"}, at_finger);
      HandFinger finger;
      finger.name = entry.key();
      finger.link = link(
          get_string(need_key(entry.value(), "link", at_finger), child_path(at_finger, "link")),
          child_path(at_finger, "link"));
      finger.center =
          get_vec3(need_key(entry.value(), "center", at_finger), child_path(at_finger, "center"));
      finger.radius =
          get_number(need_key(entry.value(), "radius", at_finger), child_path(at_finger, "radius"));
      require(finger.radius >= 0, child_path(at_finger, "radius") + ": expected a number >= 0");
      model_.fingers.push_back(finger);
    }
  }

  void read_palm() {
    // Columns of the rotation: palm normal, thumb direction, finger direction (link frame).
    const Json& palm = need_key(json_, "palm", where_);
    const std::string at_palm = at("palm");
    need_object(palm, at_palm);
    only_keys(palm, {"link", "normal", "thumb", "finger", "origin"}, at_palm);
    model_.palm.link = find_key(palm, "link")
                           ? link(get_string(palm["link"], child_path(at_palm, "link")),
                                  child_path(at_palm, "link"))
                           : 0;
    const char* axes[3] = {"normal", "thumb", "finger"};
    for (int c = 0; c < 3; ++c) {
      const std::array<double, 3> axis =
          get_vec3(need_key(palm, axes[c], at_palm), child_path(at_palm, axes[c]));
      const double length = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
      require(std::abs(length - 1) < 1e-6,
              child_path(at_palm, axes[c]) + ": expected a unit vector");
      for (int r = 0; r < 3; ++r) model_.palm.pose.rotation[3 * r + c] = axis[r];
    }
    const auto& m = model_.palm.pose.rotation;
    const double d01 = m[0] * m[1] + m[3] * m[4] + m[6] * m[7],
                 d02 = m[0] * m[2] + m[3] * m[5] + m[6] * m[8],
                 d12 = m[1] * m[2] + m[4] * m[5] + m[7] * m[8];
    const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                       m[2] * (m[3] * m[7] - m[4] * m[6]);
    require(std::abs(d01) < 1e-6 && std::abs(d02) < 1e-6 && std::abs(d12) < 1e-6 && det > 0,
            at_palm +
                ": normal, thumb and finger must be orthogonal and right-handed (normal x thumb = "
                "finger)");
    if (const Json* origin = find_key(palm, "origin")) {
      model_.palm.pose.translation = get_vec3(*origin, child_path(at_palm, "origin"));
    }
  }

  void read_self_collision() {
    model_.self_collision_buffer.assign(model_.links.size(), 0.0);
    const Json* self = find_key(json_, "self_collision");
    if (!self) return;
    const std::string at_self = at("self_collision");
    need_object(*self, at_self);
    only_keys(*self, {"ignore", "buffer"}, at_self);
    // Pairs of links whose spheres are not checked against each other.
    if (const Json* ignore = find_key(*self, "ignore")) {
      const std::string at_ignore = child_path(at_self, "ignore");
      require(ignore->is_array(), at_ignore + ": expected an array of [link, link] pairs");
      std::set<std::array<int, 2>> seen;
      for (std::size_t i = 0; i < ignore->size(); ++i) {
        const std::string at_pair = index_path(at_ignore, i);
        const Json& pair = (*ignore)[i];
        require(pair.is_array() && pair.size() == 2, at_pair + ": expected [link, link]");
        int a = link(get_string(pair[0], index_path(at_pair, 0)), index_path(at_pair, 0));
        int b = link(get_string(pair[1], index_path(at_pair, 1)), index_path(at_pair, 1));
        require(a != b, at_pair + ": a link is never checked against itself");
        if (a > b) std::swap(a, b);
        if (seen.insert({a, b}).second) model_.ignore_pairs.push_back({a, b});
      }
    }
    // Per-link padding of sphere radii for self-collision.
    if (const Json* buffer = find_key(*self, "buffer")) {
      const std::string at_buffer = child_path(at_self, "buffer");
      need_object(*buffer, at_buffer);
      for (const auto& entry : buffer->items()) {
        const std::string at_link = child_path(at_buffer, entry.key());
        const double value = get_number(entry.value(), at_link);
        require(value >= 0, at_link + ": expected a number >= 0, got " + std::to_string(value));
        model_.self_collision_buffer[link(entry.key(), at_link)] = value;
      }
    }
  }

  std::string path_, where_;
  const Json& json_;
  std::string urdf_path_, urdf_name_;
  urdf::ModelInterfaceSharedPtr urdf_;
  Tree tree_;
  std::map<std::string, int> q_order_;
  std::vector<std::string> dof_names_;
  HandModel model_;
};

}  // namespace

std::vector<ConfigKey> UrdfHand::keys() {
  return {required(string_key("path", "", {},
                              "the hand's sidecar JSON (it names the URDF); pipelines resolve it "
                              "relative to the pipeline file"))};
}

UrdfHand::UrdfHand(const Config& config) : model_(load_hand(config.string("path"))) {}

HandModel load_hand(const std::string& path) {
  const Json sidecar = parse_sidecar(read_text(path), path);
  return Builder(path, sidecar).build();
}

}  // namespace dexwrench::hands
