// Forward kinematics, its adjoint and the retraction of ONE pose, written once for both
// backends (header-only, __host__ __device__): Kinematics (kinematics.cc) runs them over
// poses with OpenMP in double, CudaKinematics (cuda_kinematics.h) one thread per pose in
// float. See kinematics.h for the layouts and the tangent coordinates.
#pragma once

#include <vector>

#include "dexwrench/math.h"

namespace dexwrench::kin {

// One joint, flattened. Local rotation at value v:
// R_o · Rot(axis, v) = c_term + cos(v) · a_minus_c + sin(v) · b_term.
enum JointKind : int { kFixedJoint = 0, kRevoluteJoint = 1, kPrismaticJoint = 2 };

template <class T>
struct JointRow {
  int parent = 0;
  int kind = kFixedJoint;
  int term_begin = 0, term_end = 0;  // range in the term table
  T offset = 0;
  T rotation[9];   // R_o
  T a_minus_c[9];  // R_o - R_o a a^T
  T b_term[9];     // R_o [a]x
  T c_term[9];     // R_o a a^T
  T translation[3];
  T axis_parent[3];  // R_o a: the axis in the parent frame
  T axis[3];         // a, in the child frame
};

template <class T>
struct TermRow {
  int dof = 0;
  T coefficient = 1;
};

// A point fixed on a link (a collision sphere centre or a contact point).
template <class T>
struct PointRow {
  int link = 0;
  T local[3];
};

// The tables of one hand (pointers into host or device memory).
template <class T>
struct Tables {
  const JointRow<T>* joints = nullptr;
  int joint_count = 0;  // links = joint_count + 1
  const TermRow<T>* terms = nullptr;
  int dofs = 0;
  const T* lower = nullptr;  // [dofs]
  const T* upper = nullptr;
};

// The same rows in another precision (the CUDA twin runs the double tables in float).
template <class To, class From>
JointRow<To> convert(const JointRow<From>& j) {
  JointRow<To> f;
  f.parent = j.parent;
  f.kind = j.kind;
  f.term_begin = j.term_begin;
  f.term_end = j.term_end;
  f.offset = static_cast<To>(j.offset);
  for (int i = 0; i < 9; ++i) {
    f.rotation[i] = static_cast<To>(j.rotation[i]);
    f.a_minus_c[i] = static_cast<To>(j.a_minus_c[i]);
    f.b_term[i] = static_cast<To>(j.b_term[i]);
    f.c_term[i] = static_cast<To>(j.c_term[i]);
  }
  for (int i = 0; i < 3; ++i) {
    f.translation[i] = static_cast<To>(j.translation[i]);
    f.axis_parent[i] = static_cast<To>(j.axis_parent[i]);
    f.axis[i] = static_cast<To>(j.axis[i]);
  }
  return f;
}
template <class To, class From>
TermRow<To> convert(const TermRow<From>& t) {
  return {t.dof, static_cast<To>(t.coefficient)};
}
template <class To, class From>
PointRow<To> convert(const PointRow<From>& p) {
  return {p.link, {static_cast<To>(p.local[0]), static_cast<To>(p.local[1]), static_cast<To>(p.local[2])}};
}
template <class To, class Row>
auto convert_all(const std::vector<Row>& rows) {
  std::vector<decltype(convert<To>(rows[0]))> out;
  for (const Row& row : rows) out.push_back(convert<To>(row));
  return out;
}

// ---- 3x3 row-major helpers ---------------------------------------------------------

template <class T>
DW_HD void mat_mul(const T* a, const T* b, T* out) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

template <class T>
DW_HD void mat_vec(const T* a, const T* v, T* out) {
  out[0] = a[0] * v[0] + a[1] * v[1] + a[2] * v[2];
  out[1] = a[3] * v[0] + a[4] * v[1] + a[5] * v[2];
  out[2] = a[6] * v[0] + a[7] * v[1] + a[8] * v[2];
}

template <class T>
DW_HD void mat_t_vec(const T* a, const T* v, T* out) {
  out[0] = a[0] * v[0] + a[3] * v[1] + a[6] * v[2];
  out[1] = a[1] * v[0] + a[4] * v[1] + a[7] * v[2];
  out[2] = a[2] * v[0] + a[5] * v[1] + a[8] * v[2];
}

template <class T>
DW_HD void cross3(const T* a, const T* b, T* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

template <class T>
DW_HD T dot3(const T* a, const T* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Rotation of a quaternion (w, x, y, z) of any non-zero norm; identity for zero.
template <class T>
DW_HD void quaternion_to_matrix(const T* quat, T* r) {
  const T n2 = quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3];
  const T s = n2 > T(0) ? T(2) / n2 : T(0);
  const T w = quat[0], x = quat[1], y = quat[2], z = quat[3];
  r[0] = T(1) - s * (y * y + z * z);
  r[1] = s * (x * y - w * z);
  r[2] = s * (x * z + w * y);
  r[3] = s * (x * y + w * z);
  r[4] = T(1) - s * (x * x + z * z);
  r[5] = s * (y * z - w * x);
  r[6] = s * (x * z - w * y);
  r[7] = s * (y * z + w * x);
  r[8] = T(1) - s * (x * x + y * y);
}

// ---- one pose -------------------------------------------------------------------------

// Link poses [L][12] (rotation row-major 9, translation 3) of q [7 + dofs].
template <class T>
DW_HD void forward_links(const Tables<T>& k, const T* q, T* poses) {
  quaternion_to_matrix(q + 3, poses);
  poses[9] = q[0];
  poses[10] = q[1];
  poses[11] = q[2];
  const T* joint_q = q + 7;
  for (int j = 0; j < k.joint_count; ++j) {
    const JointRow<T>& joint = k.joints[j];
    T value = joint.offset;
    for (int t = joint.term_begin; t < joint.term_end; ++t)
      value += k.terms[t].coefficient * joint_q[k.terms[t].dof];
    // Parent to child: origin, then motion.
    T local_r[9];
    T local_t[3] = {joint.translation[0], joint.translation[1], joint.translation[2]};
    if (joint.kind == kRevoluteJoint) {
      const T c = std::cos(value), s = std::sin(value);
      for (int i = 0; i < 9; ++i) local_r[i] = joint.c_term[i] + c * joint.a_minus_c[i] + s * joint.b_term[i];
    } else {
      for (int i = 0; i < 9; ++i) local_r[i] = joint.rotation[i];
      if (joint.kind == kPrismaticJoint)
        for (int i = 0; i < 3; ++i) local_t[i] += value * joint.axis_parent[i];
    }
    const T* parent = poses + 12 * joint.parent;
    T* child = poses + 12 * (j + 1);
    mat_mul(parent, local_r, child);
    mat_vec(parent, local_t, child + 9);
    for (int i = 0; i < 3; ++i) child[9 + i] += parent[9 + i];
  }
}

// x = R_link local + t_link.
template <class T>
DW_HD void place_point(const T* poses, const PointRow<T>& point, T* x) {
  const T* pose = poses + 12 * point.link;
  mat_vec(pose, point.local, x);
  for (int i = 0; i < 3; ++i) x[i] += pose[9 + i];
}

// Adds an adjoint g at point x on `link` to that link's force and moment sums
// acc [L][6] (moments about the root origin t0).
template <class T>
DW_HD void add_point_adjoint(T* acc, const T* t0, int link, const T* x, const T* g) {
  T* a = acc + 6 * link;
  const T r[3] = {x[0] - t0[0], x[1] - t0[1], x[2] - t0[2]};
  T moment[3];
  cross3(r, g, moment);
  for (int i = 0; i < 3; ++i) {
    a[i] += g[i];
    a[3 + i] += moment[i];
  }
}

// grad [6 + dofs] (overwritten) from the per-link sums acc [L][6] (consumed: the tree
// is folded into it) at link poses [L][12].
template <class T>
DW_HD void backward_links(const Tables<T>& k, const T* poses, T* acc, T* out) {
  const T* t0 = poses + 9;
  for (int i = 0; i < 6 + k.dofs; ++i) out[i] = T(0);
  // Up the tree: a joint sees the sums of its child's subtree, then passes them on.
  for (int j = k.joint_count - 1; j >= 0; --j) {
    const JointRow<T>& joint = k.joints[j];
    const T* child_acc = acc + 6 * (j + 1);
    if (joint.kind != kFixedJoint) {
      // World axis a = R_child axis; revolute: dE/dv = a . (M - (o - t0) x F); prismatic: a . F.
      const T* child = poses + 12 * (j + 1);
      T a[3];
      mat_vec(child, joint.axis, a);
      T d_value;
      if (joint.kind == kRevoluteJoint) {
        const T r[3] = {child[9] - t0[0], child[10] - t0[1], child[11] - t0[2]};
        T r_cross_f[3];
        cross3(r, child_acc, r_cross_f);
        const T moment[3] = {child_acc[3] - r_cross_f[0], child_acc[4] - r_cross_f[1],
                             child_acc[5] - r_cross_f[2]};
        d_value = dot3(a, moment);
      } else {
        d_value = dot3(a, child_acc);
      }
      for (int t = joint.term_begin; t < joint.term_end; ++t)
        out[6 + k.terms[t].dof] += k.terms[t].coefficient * d_value;
    }
    T* parent_acc = acc + 6 * joint.parent;
    for (int i = 0; i < 6; ++i) parent_acc[i] += child_acc[i];
  }
  // The root: dE/dt = F; dE/dδ_rot = R0^T M (moments about t0, body-frame perturbation).
  for (int i = 0; i < 3; ++i) out[i] = acc[i];
  mat_t_vec(poses, acc + 3, out + 3);
}

// out [7 + dofs] = q ⊕ delta: right-multiplied rotation, renormalized quaternion,
// joints clamped to their limits. `out` may be `q`.
template <class T>
DW_HD void retract_pose(const Tables<T>& k, const T* q, const T* delta, T* out) {
  // exp of the rotation vector as a unit quaternion (series near zero).
  const T* v = delta + 3;
  const T angle = std::sqrt(dot3(v, v));
  const bool tiny = angle < T(1e-8);
  const T ew = tiny ? T(1) - angle * angle / T(8) : std::cos(angle / T(2));
  const T es = tiny ? T(0.5) - angle * angle / T(48) : std::sin(angle / T(2)) / angle;
  const T e[3] = {es * v[0], es * v[1], es * v[2]};
  // q ⊗ e (Hamilton product): R(q ⊗ e) = R(q) R(e), then back to unit length.
  const T w = q[3], u[3] = {q[4], q[5], q[6]};
  T u_cross_e[3];
  cross3(u, e, u_cross_e);
  T quat[4] = {w * ew - dot3(u, e), w * e[0] + ew * u[0] + u_cross_e[0],
               w * e[1] + ew * u[1] + u_cross_e[1], w * e[2] + ew * u[2] + u_cross_e[2]};
  const T norm = std::sqrt(quat[0] * quat[0] + dot3(quat + 1, quat + 1));
  if (norm > T(0)) {
    for (int i = 0; i < 4; ++i) quat[i] /= norm;
  } else {
    quat[0] = T(1);
  }
  for (int i = 0; i < 3; ++i) out[i] = q[i] + delta[i];
  for (int i = 0; i < 4; ++i) out[3 + i] = quat[i];
  for (int j = 0; j < k.dofs; ++j)
    out[7 + j] = min_of(max_of(q[7 + j] + delta[6 + j], k.lower[j]), k.upper[j]);
}

}  // namespace dexwrench::kin
