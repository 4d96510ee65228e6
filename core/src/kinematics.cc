#include "dexwrench/kinematics.h"

#include <algorithm>
#include <cmath>

#include "dexwrench/error.h"

namespace dexwrench {
namespace {

// Below this many poses the OpenMP fork costs more than it saves.
constexpr int kParallelBatch = 32;

// ---- 3x3 row-major helpers ---------------------------------------------------------

inline void mat_mul(const double* a, const double* b, double* out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    }
  }
}

inline void mat_vec(const double* a, const double* v, double* out) {
  out[0] = a[0] * v[0] + a[1] * v[1] + a[2] * v[2];
  out[1] = a[3] * v[0] + a[4] * v[1] + a[5] * v[2];
  out[2] = a[6] * v[0] + a[7] * v[1] + a[8] * v[2];
}

inline void mat_t_vec(const double* a, const double* v, double* out) {
  out[0] = a[0] * v[0] + a[3] * v[1] + a[6] * v[2];
  out[1] = a[1] * v[0] + a[4] * v[1] + a[7] * v[2];
  out[2] = a[2] * v[0] + a[5] * v[1] + a[8] * v[2];
}

inline void cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

inline double dot(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Rotation of a quaternion (w, x, y, z) of any non-zero norm; identity for zero.
inline void quaternion_to_matrix(const double* quat, double* r) {
  const double n2 = quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3];
  const double s = n2 > 0 ? 2.0 / n2 : 0.0;
  const double w = quat[0], x = quat[1], y = quat[2], z = quat[3];
  r[0] = 1 - s * (y * y + z * z);
  r[1] = s * (x * y - w * z);
  r[2] = s * (x * z + w * y);
  r[3] = s * (x * y + w * z);
  r[4] = 1 - s * (x * x + z * z);
  r[5] = s * (y * z - w * x);
  r[6] = s * (x * z - w * y);
  r[7] = s * (y * z + w * x);
  r[8] = 1 - s * (x * x + y * y);
}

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
  const double n = std::sqrt(dot(quat + 1, quat + 1) + quat[0] * quat[0]);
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
    JointData& data = joints_[j];
    data.parent = joint.parent_link;
    data.type = joint.type;
    data.offset = joint.offset;
    data.term_begin = static_cast<int>(terms_.size());
    terms_.insert(terms_.end(), joint.terms.begin(), joint.terms.end());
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
}

// ---- forward ------------------------------------------------------------------------------

void Kinematics::forward_one(const double* q, double* poses) const {
  // The root: links[0] in the object frame.
  quaternion_to_matrix(q + 3, poses);
  poses[9] = q[0];
  poses[10] = q[1];
  poses[11] = q[2];

  // Down the tree: child = parent · origin · motion(value).
  const double* joint_q = q + 7;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    // The joint's value from its rule (one q entry, or several for a coupled joint).
    const JointData& joint = joints_[j];
    double value = joint.offset;
    for (int t = joint.term_begin; t < joint.term_end; ++t) {
      value += terms_[t].coefficient * joint_q[terms_[t].dof];
    }
    // The transform from the parent link to the child link: origin, then motion.
    double local_r[9];
    double local_t[3] = {joint.translation[0], joint.translation[1], joint.translation[2]};
    if (joint.type == JointType::kRevolute) {
      const double c = std::cos(value), s = std::sin(value);
      for (int i = 0; i < 9; ++i) {
        local_r[i] = joint.c_term[i] + c * joint.a_minus_c[i] + s * joint.b_term[i];
      }
    } else {
      for (int i = 0; i < 9; ++i) local_r[i] = joint.rotation[i];
      if (joint.type == JointType::kPrismatic) {
        for (int i = 0; i < 3; ++i) local_t[i] += value * joint.axis_parent[i];
      }
    }
    // Compose with the parent's object-frame pose.
    const double* parent = poses + 12 * joint.parent;
    double* child = poses + 12 * (j + 1);
    mat_mul(parent, local_r, child);
    mat_vec(parent, local_t, child + 9);
    for (int i = 0; i < 3; ++i) child[9 + i] += parent[9 + i];
  }
}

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
  const HandFinger* finger_data = model_.fingers.data();
  const int* finger_index = state.fingers.data();
#pragma omp parallel for schedule(static) if (batch >= kParallelBatch)
  for (int b = 0; b < batch; ++b) {
    double* poses = state.link_poses.data() + static_cast<std::size_t>(b) * L * 12;
    forward_one(q + static_cast<std::size_t>(b) * D, poses);
    double* spheres = state.spheres.data() + static_cast<std::size_t>(b) * S * 3;
    for (int s = 0; s < S; ++s) {
      const double* pose = poses + 12 * spheres_[s].link;
      mat_vec(pose, spheres_[s].local, spheres + 3 * s);
      for (int i = 0; i < 3; ++i) spheres[3 * s + i] += pose[9 + i];
    }
    double* contacts = state.contacts.data() + static_cast<std::size_t>(b) * m * 3;
    for (int c = 0; c < m; ++c) {
      const HandFinger& finger = finger_data[finger_index[c]];
      const double* pose = poses + 12 * finger.link;
      mat_vec(pose, finger.center.data(), contacts + 3 * c);
      for (int i = 0; i < 3; ++i) contacts[3 * c + i] += pose[9 + i];
    }
  }
}

// ---- backward -----------------------------------------------------------------------------

void Kinematics::backward(KinematicsState& state, const double* d_spheres, const double* d_contacts,
                          double* grad) const {
  const int batch = state.batch, L = link_count(), S = sphere_count(), T = tangent_size();
  const int m = static_cast<int>(state.fingers.size());
  state.scratch.resize(static_cast<std::size_t>(batch) * L * 6);
  const HandFinger* finger_data = model_.fingers.data();

#pragma omp parallel for schedule(static) if (batch >= kParallelBatch)
  for (int b = 0; b < batch; ++b) {
    const double* poses = state.link_poses.data() + static_cast<std::size_t>(b) * L * 12;
    const double* t0 = poses + 9;
    // Per link: force F = sum g and moment M = sum (x - t0) x g of the adjoints on it.
    double* acc = state.scratch.data() + static_cast<std::size_t>(b) * L * 6;
    std::fill(acc, acc + 6 * L, 0.0);
    auto add_point = [&](int link, const double* x, const double* g) {
      double* a = acc + 6 * link;
      const double r[3] = {x[0] - t0[0], x[1] - t0[1], x[2] - t0[2]};
      double moment[3];
      cross(r, g, moment);
      for (int i = 0; i < 3; ++i) {
        a[i] += g[i];
        a[3 + i] += moment[i];
      }
    };
    if (d_spheres) {
      const double* x = state.spheres.data() + static_cast<std::size_t>(b) * S * 3;
      const double* g = d_spheres + static_cast<std::size_t>(b) * S * 3;
      for (int s = 0; s < S; ++s) add_point(spheres_[s].link, x + 3 * s, g + 3 * s);
    }
    if (d_contacts) {
      const double* x = state.contacts.data() + static_cast<std::size_t>(b) * m * 3;
      const double* g = d_contacts + static_cast<std::size_t>(b) * m * 3;
      for (int c = 0; c < m; ++c) {
        add_point(finger_data[state.fingers[c]].link, x + 3 * c, g + 3 * c);
      }
    }

    // Up the tree: a joint sees the sums of its child's subtree, then passes them on.
    double* out = grad + static_cast<std::size_t>(b) * T;
    std::fill(out, out + T, 0.0);
    for (int j = static_cast<int>(joints_.size()) - 1; j >= 0; --j) {
      const JointData& joint = joints_[j];
      const double* child_acc = acc + 6 * (j + 1);
      if (joint.type != JointType::kFixed) {
        // World axis a = R_child axis; revolute: dE/dv = a . (M - (o - t0) x F); prismatic: a . F.
        const double* child = poses + 12 * (j + 1);
        double a[3];
        mat_vec(child, joint.axis, a);
        double d_value;
        if (joint.type == JointType::kRevolute) {
          const double r[3] = {child[9] - t0[0], child[10] - t0[1], child[11] - t0[2]};
          double r_cross_f[3];
          cross(r, child_acc, r_cross_f);
          const double moment[3] = {child_acc[3] - r_cross_f[0], child_acc[4] - r_cross_f[1],
                                    child_acc[5] - r_cross_f[2]};
          d_value = dot(a, moment);
        } else {
          d_value = dot(a, child_acc);
        }
        for (int t = joint.term_begin; t < joint.term_end; ++t) {
          out[6 + terms_[t].dof] += terms_[t].coefficient * d_value;
        }
      }
      double* parent_acc = acc + 6 * joint.parent;
      for (int i = 0; i < 6; ++i) parent_acc[i] += child_acc[i];
    }

    // The root: dE/dt = F; dE/dδ_rot = R0^T M (moments about t0, body-frame perturbation).
    for (int i = 0; i < 3; ++i) out[i] = acc[i];
    mat_t_vec(poses, acc + 3, out + 3);
  }
}

// ---- Jacobian of one point -------------------------------------------------------------

void Kinematics::point_jacobian(const double* q, int link, const double* local,
                                double* jacobian) const {
  require(link >= 0 && link < link_count(),
          "Kinematics::point_jacobian: link index " + std::to_string(link) + " out of range");
  const int T = tangent_size();
  std::vector<double> poses(static_cast<std::size_t>(link_count()) * 12);
  forward_one(q, poses.data());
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
    cross(column_k, r0, v);
    add_column(3 + k, v, 1.0);
  }

  // Joints on the path to the root: a x (x - o) (revolute) or a (prismatic), through the rules.
  for (int l = link; l != 0; l = joints_[l - 1].parent) {
    const JointData& joint = joints_[l - 1];
    if (joint.type == JointType::kFixed) continue;
    const double* child = poses.data() + 12 * l;
    double a[3], v[3];
    mat_vec(child, joint.axis, a);
    if (joint.type == JointType::kRevolute) {
      const double r[3] = {x[0] - child[9], x[1] - child[10], x[2] - child[11]};
      cross(a, r, v);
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
  const int D = q_size(), T = tangent_size(), n = dof_count();
  for (int b = 0; b < batch; ++b) {
    const double* qb = q + static_cast<std::size_t>(b) * D;
    const double* db = delta + static_cast<std::size_t>(b) * T;
    double* ob = out + static_cast<std::size_t>(b) * D;

    // exp of the rotation vector as a unit quaternion (series near zero).
    const double* v = db + 3;
    const double angle = std::sqrt(dot(v, v));
    const double ew = angle < 1e-8 ? 1 - angle * angle / 8 : std::cos(angle / 2);
    const double es = angle < 1e-8 ? 0.5 - angle * angle / 48 : std::sin(angle / 2) / angle;
    const double e[3] = {es * v[0], es * v[1], es * v[2]};

    // q ⊗ e (Hamilton product): R(q ⊗ e) = R(q) R(e), then back to unit length.
    const double w = qb[3], u[3] = {qb[4], qb[5], qb[6]};
    double u_cross_e[3];
    cross(u, e, u_cross_e);
    double quat[4] = {w * ew - dot(u, e), w * e[0] + ew * u[0] + u_cross_e[0],
                      w * e[1] + ew * u[1] + u_cross_e[1], w * e[2] + ew * u[2] + u_cross_e[2]};
    const double norm = std::sqrt(quat[0] * quat[0] + dot(quat + 1, quat + 1));
    if (norm > 0) {
      for (double& c : quat) c /= norm;
    } else {
      quat[0] = 1;
    }

    // Translation and joints are additive; joints stay inside their limits.
    for (int i = 0; i < 3; ++i) ob[i] = qb[i] + db[i];
    for (int i = 0; i < 4; ++i) ob[3 + i] = quat[i];
    for (int j = 0; j < n; ++j) {
      ob[7 + j] = std::clamp(qb[7 + j] + db[6 + j], model_.dofs[j].lower, model_.dofs[j].upper);
    }
  }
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
  forward_one(q.data(), poses.data());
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
