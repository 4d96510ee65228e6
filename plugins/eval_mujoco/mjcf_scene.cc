#include "mjcf_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace dexwrench::mujoco_eval {
namespace {

std::string fmt(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", x);
  return buffer;
}

template <typename T>
std::string list(const T& values) {
  std::string out;
  for (double v : values) out += (out.empty() ? "" : " ") + fmt(v);
  return out;
}

// Names go into XML attributes.
std::string xml_name(const std::string& name) {
  std::string out;
  for (char c : name) out += (c == '"' || c == '<' || c == '>' || c == '&') ? '_' : c;
  return out;
}

class SceneWriter {
 public:
  SceneWriter(const EvalScene& scene, const SceneSettings& settings) : scene_(scene), settings_(settings) {
    const HandModel& hand = scene.hand;
    children_.resize(hand.links.size());
    for (std::size_t j = 0; j < hand.joints.size(); ++j) children_[hand.joints[j].parent_link].push_back(j);
    spheres_.resize(hand.links.size());
    for (const auto& s : hand.spheres) spheres_[s.link].push_back(&s);
  }

  std::string write(const double* root) {
    const double mu = settings_.mu > 0 ? settings_.mu : scene_.friction.mu;
    out_ << "<mujoco model=\"dexwrench " << xml_name(scene_.hand.name) << " " << xml_name(scene_.object.name)
         << "\">\n"
         << "  <compiler angle=\"radian\" boundmass=\"0.001\" boundinertia=\"1e-7\"/>\n"
         << "  <option timestep=\"" << fmt(settings_.timestep) << "\" gravity=\"0 0 0\" integrator=\"" << settings_.integrator << "\""
         << " cone=\"elliptic\" impratio=\"" << fmt(settings_.impratio) << "\" noslip_iterations=\""
         << settings_.noslip_iterations << "\"/>\n"
         << "  <default>\n"
         << "    <geom condim=\"" << settings_.condim << "\" friction=\"" << fmt(mu) << " "
         << fmt(settings_.torsional) << " 0.0001\"/>\n"
         << "    <joint damping=\"" << fmt(settings_.joint_damping) << "\" armature=\"0.001\"/>\n"
         << "  </default>\n";
    write_assets();
    out_ << "  <worldbody>\n";
    write_hand(root);
    write_object();
    out_ << "  </worldbody>\n";
    write_equalities();
    write_actuators();
    out_ << "</mujoco>\n";
    return out_.str();
  }

 private:
  std::vector<const ConvexPiece*> pieces() const {
    std::vector<const ConvexPiece*> out;
    for (const auto& p : scene_.object.pieces) out.push_back(&p);
    if (out.empty()) {
      whole_.vertices = scene_.object.vertices;
      out.push_back(&whole_);
    }
    return out;
  }

  void write_assets() {
    out_ << "  <asset>\n";
    const auto all = pieces();
    for (std::size_t i = 0; i < all.size(); ++i)
      out_ << "    <mesh name=\"piece" << i << "\" vertex=\"" << list(all[i]->vertices) << "\"/>\n";
    out_ << "  </asset>\n";
  }

  void write_geoms(int link, const std::string& indent) {
    const char* stiff = settings_.stiff_hand ? " solimp=\"0.5 0.99 0.0001\" solref=\"0.005 1\"" : "";
    for (const CollisionSphere* s : spheres_[link])
      out_ << indent << "<geom type=\"sphere\" size=\"" << fmt(s->radius) << "\" pos=\"" << list(s->center)
           << "\" contype=\"1\" conaffinity=\"0\"" << stiff << " rgba=\"0.8 0.6 0.5 1\"/>\n";
  }

  void write_link(int link, const std::string& indent) {
    const HandModel& hand = scene_.hand;
    write_geoms(link, indent);
    for (std::size_t j : children_[link]) {
      const HandJoint& joint = hand.joints[j];
      const int child = joint.child_link;
      out_ << indent << "<body name=\"hand:" << xml_name(hand.links[child].name) << "\" pos=\""
           << list(joint.origin.translation) << "\" quat=\"" << list(quaternion_of(joint.origin.rotation))
           << "\">\n";
      if (joint.type != JointType::kFixed) {
        out_ << indent << "  <joint name=\"hand:" << xml_name(joint.name) << "\" type=\""
             << (joint.type == JointType::kRevolute ? "hinge" : "slide") << "\" axis=\"" << list(joint.axis)
             << "\"";
        const int dof = own_dof(static_cast<int>(j));
        if (dof >= 0)
          out_ << " limited=\"true\" range=\"" << fmt(hand.dofs[dof].lower) << " " << fmt(hand.dofs[dof].upper)
               << "\"";
        out_ << "/>\n";
      }
      write_link(child, indent + "  ");
      out_ << indent << "</body>\n";
    }
  }

  // The dof whose q entry drives joint j one to one, or -1 (a coupled or fixed joint).
  int own_dof(int j) const {
    const HandJoint& joint = scene_.hand.joints[j];
    if (joint.terms.size() != 1 || joint.terms[0].coefficient != 1 || joint.offset != 0) return -1;
    const int dof = joint.terms[0].dof;
    return scene_.hand.dofs[dof].joint == j ? dof : -1;
  }

  void write_hand(const double* root) {
    const HandModel& hand = scene_.hand;
    const double identity[7] = {0, 0, 0, 1, 0, 0, 0};
    const double* r = root ? root : identity;
    const std::string pose = "pos=\"" + fmt(r[0]) + " " + fmt(r[1]) + " " + fmt(r[2]) + "\" quat=\"" + fmt(r[3]) +
                             " " + fmt(r[4]) + " " + fmt(r[5]) + " " + fmt(r[6]) + "\"";
    const std::string root_name = "hand:" + xml_name(hand.links[0].name);
    if (settings_.weld_root) {
      out_ << "    <body name=\"hand:mocap\" mocap=\"true\" " << pose << "/>\n"
           << "    <body name=\"" << root_name << "\" " << pose << ">\n"
           << "      <freejoint name=\"hand:root\"/>\n";
    } else {
      out_ << "    <body name=\"" << root_name << "\" mocap=\"true\" " << pose << ">\n";
    }
    write_link(0, "      ");
    out_ << "    </body>\n";
  }

  void write_object() {
    // Mass on the bounding box of the moving pieces, as a solid box of that size.
    double lo[3], hi[3];
    for (int c = 0; c < 3; ++c) lo[c] = std::numeric_limits<double>::infinity(), hi[c] = -lo[c];
    const auto all = pieces();
    for (const ConvexPiece* p : all) {
      if (p->fixed) continue;
      for (std::size_t v = 0; v < p->vertices.size(); v += 3)
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p->vertices[v + c]), hi[c] = std::max(hi[c], p->vertices[v + c]);
    }
    const double M = settings_.object_mass;
    double size[3], centre[3];
    for (int c = 0; c < 3; ++c) size[c] = std::max(hi[c] - lo[c], 1e-3), centre[c] = 0.5 * (lo[c] + hi[c]);
    const double inertia[3] = {M / 12 * (size[1] * size[1] + size[2] * size[2]),
                               M / 12 * (size[0] * size[0] + size[2] * size[2]),
                               M / 12 * (size[0] * size[0] + size[1] * size[1])};
    const Articulation& a = scene_.articulation;
    out_ << "    <body name=\"object\">\n"
         << "      <inertial pos=\"" << list(centre) << "\" mass=\"" << fmt(M) << "\" diaginertia=\""
         << list(inertia) << "\"/>\n";
    if (a.type == "free") out_ << "      <freejoint name=\"object:joint\"/>\n";
    else
      out_ << "      <joint name=\"object:joint\" type=\"" << a.type << "\" axis=\"" << list(a.axis) << "\" pos=\""
           << list(a.anchor) << "\" damping=\"" << fmt(settings_.object_damping) << "\"/>\n";
    for (std::size_t i = 0; i < all.size(); ++i)
      if (!all[i]->fixed)
        out_ << "      <geom type=\"mesh\" mesh=\"piece" << i
             << "\" contype=\"0\" conaffinity=\"1\" rgba=\"0.3 0.5 0.8 1\"/>\n";
    out_ << "    </body>\n";
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all[i]->fixed)
        out_ << "    <geom name=\"fixed" << i << "\" type=\"mesh\" mesh=\"piece" << i
             << "\" contype=\"0\" conaffinity=\"1\" rgba=\"0.6 0.6 0.6 1\"/>\n";
  }

  // The root's weld to its mocap body, and the joints that move with others: a joint whose
  // angle is the same combination of dofs as an earlier joint's (Shadow's J2 and J1 both
  // at (q_J1 + q_J2) / 2) equals that joint; a joint that follows one dof driving a joint of
  // its own is that joint's linear function.
  void write_equalities() {
    const HandModel& hand = scene_.hand;
    std::ostringstream eq;
    if (settings_.weld_root)
      eq << "    <weld body1=\"hand:mocap\" body2=\"hand:" << xml_name(hand.links[0].name)
         << "\" solimp=\"0.9 0.95 0.001 0.5 2\"/>\n";
    const auto same_angle = [&](const HandJoint& a, const HandJoint& b) {
      if (a.offset != b.offset || a.terms.size() != b.terms.size()) return false;
      for (std::size_t t = 0; t < a.terms.size(); ++t)
        if (a.terms[t].dof != b.terms[t].dof || a.terms[t].coefficient != b.terms[t].coefficient) return false;
      return true;
    };
    const auto equality = [&](const HandJoint& follower, const HandJoint& leader, double offset, double coefficient) {
      eq << "    <joint joint1=\"hand:" << xml_name(follower.name) << "\" joint2=\"hand:" << xml_name(leader.name)
         << "\" polycoef=\"" << fmt(offset) << " " << fmt(coefficient) << " 0 0 0\"/>\n";
    };
    for (std::size_t j = 0; j < hand.joints.size(); ++j) {
      const HandJoint& joint = hand.joints[j];
      if (joint.type == JointType::kFixed || own_dof(static_cast<int>(j)) >= 0 || joint.terms.empty()) continue;
      int leader = -1;
      for (std::size_t k = 0; k < j && leader < 0; ++k)
        if (hand.joints[k].type != JointType::kFixed && same_angle(hand.joints[k], joint)) leader = static_cast<int>(k);
      if (leader >= 0) {
        equality(joint, hand.joints[leader], 0, 1);
      } else if (joint.terms.size() == 1) {
        const HandDof& driver = hand.dofs[joint.terms[0].dof];
        if (driver.joint != static_cast<int>(j) && own_dof(driver.joint) >= 0)
          equality(joint, hand.joints[driver.joint], joint.offset, joint.terms[0].coefficient);
      }
    }
    if (!eq.str().empty()) out_ << "  <equality>\n" << eq.str() << "  </equality>\n";
  }

  void write_actuators() {
    const HandModel& hand = scene_.hand;
    out_ << "  <actuator>\n";
    for (const HandDof& dof : hand.dofs)
      out_ << "    <position name=\"act:" << xml_name(dof.name) << "\" joint=\"hand:"
           << xml_name(hand.joints[dof.joint].name) << "\" kp=\"" << fmt(settings_.kp)
           << "\" forcelimited=\"true\" forcerange=\"" << fmt(-settings_.force_limit) << " "
           << fmt(settings_.force_limit) << "\" ctrllimited=\"true\" ctrlrange=\"" << fmt(dof.lower) << " "
           << fmt(dof.upper) << "\"/>\n";
    out_ << "  </actuator>\n";
  }

  const EvalScene& scene_;
  const SceneSettings& settings_;
  std::vector<std::vector<std::size_t>> children_;
  std::vector<std::vector<const CollisionSphere*>> spheres_;
  mutable ConvexPiece whole_;
  std::ostringstream out_;
};

}  // namespace

std::array<double, 4> quaternion_of(const std::array<double, 9>& R) {
  // Shepperd's method: pick the largest of w, x, y, z for stability.
  const double t = R[0] + R[4] + R[8];
  std::array<double, 4> q;
  if (t > 0) {
    const double s = 2 * std::sqrt(1 + t);
    q = {0.25 * s, (R[7] - R[5]) / s, (R[2] - R[6]) / s, (R[3] - R[1]) / s};
  } else if (R[0] > R[4] && R[0] > R[8]) {
    const double s = 2 * std::sqrt(1 + R[0] - R[4] - R[8]);
    q = {(R[7] - R[5]) / s, 0.25 * s, (R[1] + R[3]) / s, (R[2] + R[6]) / s};
  } else if (R[4] > R[8]) {
    const double s = 2 * std::sqrt(1 + R[4] - R[0] - R[8]);
    q = {(R[2] - R[6]) / s, (R[1] + R[3]) / s, 0.25 * s, (R[5] + R[7]) / s};
  } else {
    const double s = 2 * std::sqrt(1 + R[8] - R[0] - R[4]);
    q = {(R[3] - R[1]) / s, (R[2] + R[6]) / s, (R[5] + R[7]) / s, 0.25 * s};
  }
  if (q[0] < 0) for (double& x : q) x = -x;
  return q;
}

std::string scene_mjcf(const EvalScene& scene, const SceneSettings& settings, const double* root) {
  return SceneWriter(scene, settings).write(root);
}

}  // namespace dexwrench::mujoco_eval
