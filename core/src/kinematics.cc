#include "dexwrench/kinematics.h"

#include <algorithm>
#include <cmath>

#include "dexwrench/error.h"

namespace dexwrench {
namespace {

// Below this many poses the OpenMP fork costs more than it saves.
constexpr int kParallelBatch = 32;

using kin::cross3;
using kin::dot3;
using kin::mat_mul;
using kin::mat_t_vec;
using kin::mat_vec;

// Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method: the largest pivot).
void matrix_to_quaternion(const double* r, double* quat) {
  const double trace = r[0] + r[4] + r[8];
  if (trace > 0) {
    const double s = 2 * std::sqrt(1 + trace);
    quat[0] = s / 4;
    quat[1] = (r[7] - r[5]) / s;
    quat[2] = (r[2] - r[6]) / s;
    quat[3] = (r[3] - r[1]) / s;
  } else if (r[0] > r[4] && r[0] > r[8]) {
    const double s = 2 * std::sqrt(1 + r[0] - r[4] - r[8]);
    quat[0] = (r[7] - r[5]) / s;
    quat[1] = s / 4;
    quat[2] = (r[1] + r[3]) / s;
    quat[3] = (r[2] + r[6]) / s;
  } else if (r[4] > r[8]) {
    const double s = 2 * std::sqrt(1 + r[4] - r[0] - r[8]);
    quat[0] = (r[2] - r[6]) / s;
    quat[1] = (r[1] + r[3]) / s;
    quat[2] = s / 4;
    quat[3] = (r[5] + r[7]) / s;
  } else {
    const double s = 2 * std::sqrt(1 + r[8] - r[0] - r[4]);
    quat[0] = (r[3] - r[1]) / s;
    quat[1] = (r[2] + r[6]) / s;
    quat[2] = (r[5] + r[7]) / s;
    quat[3] = s / 4;
  }
  // One sign for a rotation: w >= 0.
  const double sign = quat[0] < 0 ? -1.0 : 1.0;
  const double n = std::sqrt(dot3(quat + 1, quat + 1) + quat[0] * quat[0]);
  for (int i = 0; i < 4; ++i) quat[i] *= sign / n;
}

}  // namespace

// ---- construction ---------------------------------------------------------------------

Kinematics::Kinematics(HandModel model, const std::string& where) : model_(std::move(model)) {
  check_hand(model_, where);

  // Per joint: R_o · Rot(a, v) = R_o a a^T + cos v (R_o - R_o a a^T) + sin v R_o [a]x.
  joints_.resize(model_.joints.size());
  for (std::size_t j = 0; j < model_.joints.size(); ++j) {
    const HandJoint& joint = model_.joints[j];
    kin::JointRow<double>& data = joints_[j];
    data.parent = joint.parent_link;
    data.kind = joint.type == JointType::kRevolute    ? kin::kRevoluteJoint
                : joint.type == JointType::kPrismatic ? kin::kPrismaticJoint
                                                      : kin::kFixedJoint;
    data.offset = joint.offset;
    data.term_begin = static_cast<int>(terms_.size());
    for (const JointTerm& term : joint.terms) terms_.push_back({term.dof, term.coefficient});
    data.term_end = static_cast<int>(terms_.size());
    const double* ro = joint.origin.rotation.data();
    const double* a = joint.axis.data();
    const double outer[9] = {a[0] * a[0], a[0] * a[1], a[0] * a[2], a[1] * a[0], a[1] * a[1],
                             a[1] * a[2], a[2] * a[0], a[2] * a[1], a[2] * a[2]};
    const double skew[9] = {0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0};
    mat_mul(ro, outer, data.c_term);
    mat_mul(ro, skew, data.b_term);
    for (int i = 0; i < 9; ++i) {
      data.rotation[i] = ro[i];
      data.a_minus_c[i] = ro[i] - data.c_term[i];
    }
    for (int i = 0; i < 3; ++i) {
      data.translation[i] = joint.origin.translation[i];
      data.axis[i] = a[i];
    }
    mat_vec(ro, a, data.axis_parent);
  }

  // Sphere centres, flattened.
  spheres_.resize(model_.spheres.size());
  for (std::size_t s = 0; s < model_.spheres.size(); ++s) {
    spheres_[s].link = model_.spheres[s].link;
    for (int i = 0; i < 3; ++i) spheres_[s].local[i] = model_.spheres[s].center[i];
  }
  for (const HandDof& dof : model_.dofs) {
    lower_.push_back(dof.lower);
    upper_.push_back(dof.upper);
  }
}

std::vector<kin::PointRow<double>> Kinematics::finger_rows(const std::vector<int>& fingers) const {
  std::vector<kin::PointRow<double>> rows;
  for (int f : fingers) {
    require(f >= 0 && f < static_cast<int>(model_.fingers.size()),
            "Kinematics: finger index " + std::to_string(f) + " out of range");
    const HandFinger& finger = model_.fingers[f];
    rows.push_back({finger.link, {finger.center[0], finger.center[1], finger.center[2]}});
  }
  return rows;
}

// ---- forward ------------------------------------------------------------------------------

void Kinematics::forward(const double* q, int batch, const std::vector<int>& fingers,
                         KinematicsState& state) const {
  for (int f : fingers) {
    require(f >= 0 && f < static_cast<int>(model_.fingers.size()),
            "Kinematics::forward: finger index " + std::to_string(f) + " out of range");
  }
  const int L = link_count(), S = sphere_count(), D = q_size();
  const int m = static_cast<int>(fingers.size());
  state.batch = batch;
  state.fingers = fingers;
  state.link_poses.resize(static_cast<std::size_t>(batch) * L * 12);
  state.spheres.resize(static_cast<std::size_t>(batch) * S * 3);
  state.contacts.resize(static_cast<std::size_t>(batch) * m * 3);

  // Each pose alone: link poses, then points x = R_link c + t_link.
  const std::vector<kin::PointRow<double>> contact_rows = finger_rows(fingers);
  const kin::Tables<double> k = tables();
#pragma omp parallel for schedule(static) if (batch >= kParallelBatch)
  for (int b = 0; b < batch; ++b) {
    double* poses = state.link_poses.data() + static_cast<std::size_t>(b) * L * 12;
    kin::forward_links(k, q + static_cast<std::size_t>(b) * D, poses);
    double* spheres = state.spheres.data() + static_cast<std::size_t>(b) * S * 3;
    for (int s = 0; s < S; ++s) kin::place_point(poses, spheres_[s], spheres + 3 * s);
    double* contacts = state.contacts.data() + static_cast<std::size_t>(b) * m * 3;
    for (int c = 0; c < m; ++c) kin::place_point(poses, contact_rows[c], contacts + 3 * c);
  }
}

// ---- backward -----------------------------------------------------------------------------

void Kinematics::backward(KinematicsState& state, const double* d_spheres, const double* d_contacts,
                          double* grad) const {
  const int batch = state.batch, L = link_count(), S = sphere_count(), T = tangent_size();
  const int m = static_cast<int>(state.fingers.size());
  state.scratch.resize(static_cast<std::size_t>(batch) * L * 6);
  const std::vector<kin::PointRow<double>> contact_rows = finger_rows(state.fingers);
  const kin::Tables<double> k = tables();

#pragma omp parallel for schedule(static) if (batch >= kParallelBatch)
  for (int b = 0; b < batch; ++b) {
    const double* poses = state.link_poses.data() + static_cast<std::size_t>(b) * L * 12;
    // Per link: force F = sum g and moment M = sum (x - t0) x g of the adjoints on it.
    double* acc = state.scratch.data() + static_cast<std::size_t>(b) * L * 6;
    std::fill(acc, acc + 6 * L, 0.0);
    if (d_spheres) {
      const double* x = state.spheres.data() + static_cast<std::size_t>(b) * S * 3;
      const double* g = d_spheres + static_cast<std::size_t>(b) * S * 3;
      for (int s = 0; s < S; ++s) kin::add_point_adjoint(acc, poses + 9, spheres_[s].link, x + 3 * s, g + 3 * s);
    }
    if (d_contacts) {
      const double* x = state.contacts.data() + static_cast<std::size_t>(b) * m * 3;
      const double* g = d_contacts + static_cast<std::size_t>(b) * m * 3;
      for (int c = 0; c < m; ++c) kin::add_point_adjoint(acc, poses + 9, contact_rows[c].link, x + 3 * c, g + 3 * c);
    }
    kin::backward_links(k, poses, acc, grad + static_cast<std::size_t>(b) * T);
  }
}

// ---- Jacobian of one point -------------------------------------------------------------

void Kinematics::point_jacobian(const double* q, int link, const double* local,
                                double* jacobian) const {
  require(link >= 0 && link < link_count(),
          "Kinematics::point_jacobian: link index " + std::to_string(link) + " out of range");
  const int T = tangent_size();
  std::vector<double> poses(static_cast<std::size_t>(link_count()) * 12);
  kin::forward_links(tables(), q, poses.data());
  const double* pose = poses.data() + 12 * link;
  double x[3];
  mat_vec(pose, local, x);
  for (int i = 0; i < 3; ++i) x[i] += pose[9 + i];
  std::fill(jacobian, jacobian + 3 * T, 0.0);
  auto add_column = [&](int column, const double* v, double scale) {
    for (int i = 0; i < 3; ++i) jacobian[i * T + column] += scale * v[i];
  };

  // Translation: identity. Rotation: column k = (R0 e_k) x (x - t0).
  const double r0[3] = {x[0] - poses[9], x[1] - poses[10], x[2] - poses[11]};
  for (int k = 0; k < 3; ++k) {
    const double unit[3] = {k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0};
    add_column(k, unit, 1.0);
    const double column_k[3] = {poses[k], poses[3 + k], poses[6 + k]};
    double v[3];
    cross3(column_k, r0, v);
    add_column(3 + k, v, 1.0);
  }

  // Joints on the path to the root: a x (x - o) (revolute) or a (prismatic), through the rules.
  for (int l = link; l != 0; l = joints_[l - 1].parent) {
    const kin::JointRow<double>& joint = joints_[l - 1];
    if (joint.kind == kin::kFixedJoint) continue;
    const double* child = poses.data() + 12 * l;
    double a[3], v[3];
    mat_vec(child, joint.axis, a);
    if (joint.kind == kin::kRevoluteJoint) {
      const double r[3] = {x[0] - child[9], x[1] - child[10], x[2] - child[11]};
      cross3(a, r, v);
    } else {
      for (int i = 0; i < 3; ++i) v[i] = a[i];
    }
    for (int t = joint.term_begin; t < joint.term_end; ++t) {
      add_column(6 + terms_[t].dof, v, terms_[t].coefficient);
    }
  }
}

// ---- steps and limits ---------------------------------------------------------------------

void Kinematics::retract(const double* q, const double* delta, int batch, double* out) const {
  const int D = q_size(), T = tangent_size();
  const kin::Tables<double> k = tables();
  for (int b = 0; b < batch; ++b)
    kin::retract_pose(k, q + static_cast<std::size_t>(b) * D, delta + static_cast<std::size_t>(b) * T,
                      out + static_cast<std::size_t>(b) * D);
}

void Kinematics::clamp_joints(double* q, int batch) const {
  const int D = q_size(), n = dof_count();
  for (int b = 0; b < batch; ++b) {
    double* joints = q + static_cast<std::size_t>(b) * D + 7;
    for (int j = 0; j < n; ++j)
      joints[j] = std::clamp(joints[j], model_.dofs[j].lower, model_.dofs[j].upper);
  }
}

void Kinematics::joint_limit_violation(const double* q, int batch, double* violation,
                                       double* grad) const {
  const int D = q_size(), T = tangent_size(), n = dof_count();
  for (int b = 0; b < batch; ++b) {
    const double* joints = q + static_cast<std::size_t>(b) * D + 7;
    double* g = grad ? grad + static_cast<std::size_t>(b) * T : nullptr;
    if (g) std::fill(g, g + T, 0.0);
    double sum = 0;
    for (int j = 0; j < n; ++j) {
      const double below = model_.dofs[j].lower - joints[j],
                   above = joints[j] - model_.dofs[j].upper;
      if (below > 0) {
        sum += below;
        if (g) g[6 + j] = -1;
      } else if (above > 0) {
        sum += above;
        if (g) g[6 + j] = 1;
      }
    }
    violation[b] = sum;
  }
}

void Kinematics::root_pose_for_palm(const double* palm_rotation, const double* palm_position,
                                    const double* joints, double* q_root) const {
  // The palm frame in the root frame at these joints: T_rp = T_root,link · T_link,palm.
  std::vector<double> q = seed_pose(model_);
  if (joints) std::copy(joints, joints + dof_count(), q.begin() + 7);
  std::vector<double> poses(static_cast<std::size_t>(link_count()) * 12);
  kin::forward_links(tables(), q.data(), poses.data());
  const double* link = poses.data() + 12 * model_.palm.link;
  double r_rp[9], t_rp[3];
  mat_mul(link, model_.palm.pose.rotation.data(), r_rp);
  mat_vec(link, model_.palm.pose.translation.data(), t_rp);
  for (int i = 0; i < 3; ++i) t_rp[i] += link[9 + i];

  // Root = palm · T_rp^-1: R = R_palm R_rp^T, t = t_palm - R t_rp.
  double r_rp_t[9];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r_rp_t[3 * i + j] = r_rp[3 * j + i];
  }
  double r[9], rt[3];
  mat_mul(palm_rotation, r_rp_t, r);
  mat_vec(r, t_rp, rt);
  for (int i = 0; i < 3; ++i) q_root[i] = palm_position[i] - rt[i];
  matrix_to_quaternion(r, q_root + 3);
}

}  // namespace dexwrench
