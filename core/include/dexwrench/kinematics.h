// Batched forward kinematics of a hand and its reverse-mode derivatives.
//
// For B poses q [B][D] (D = 7 + n: root translation, root quaternion w x y z, joints) it gives
// the object-frame poses of all links, the collision sphere centres [B][S][3] and the contact
// points of a chosen subset of m fingers [B][m][3]. `backward` turns adjoints of those points
// into dE/dq in tangent coordinates [B][T], T = 6 + n.
//
// Tangent coordinates and the perturbation q ⊕ δ (what `retract` applies):
//   translation  t' = t + δ[0:3]
//   rotation     R(q') = R(q) · exp([δ[3:6]]×)     (right, body-frame perturbation)
//   joints       q'_j = q_j + δ[6 + j]             (`retract` then clamps to the limits)
// The quaternion's norm is ignored (it is normalized before use).
//
//   Kinematics kinematics(hand);
//   KinematicsState state;
//   kinematics.forward(q.data(), batch, fingers, state);   // state.spheres, state.contacts
//   ... energies fill d_spheres [B][S][3] and d_contacts [B][m][3] ...
//   kinematics.backward(state, d_spheres.data(), d_contacts.data(), grad.data());  // [B][T]
//   kinematics.retract(q.data(), step.data(), batch, q.data());
//
// The CPU code runs poses in parallel with OpenMP; each pose is computed alone, so results
// are bit for bit the same for any thread count and batch position. State buffers only grow:
// calls after the first with the same sizes allocate nothing.
#pragma once

#include <string>
#include <vector>

#include "dexwrench/hand.h"
#include "dexwrench/kinematics_loops.h"

namespace dexwrench {

// Results of `forward` and scratch for `backward`; owned by the caller and reused.
struct KinematicsState {
  int batch = 0;
  std::vector<int> fingers;        // [m] indices into HandModel::fingers, contact order
  std::vector<double> link_poses;  // [B][L][12]: rotation row-major (9), translation (3)
  std::vector<double> spheres;     // [B][S][3] collision sphere centres
  std::vector<double> contacts;    // [B][m][3] contact points x^i
  std::vector<double> scratch;     // [B][L][6] backward: per-link force and moment sums
};

class Kinematics {
 public:
  // Checks the model (Error naming `where`) and precomputes per-joint constants.
  explicit Kinematics(HandModel model, const std::string& where = "hand");

  const HandModel& model() const { return model_; }
  int dof_count() const { return model_.dof_count(); }
  int q_size() const { return model_.q_size(); }
  int tangent_size() const { return model_.tangent_size(); }
  int link_count() const { return static_cast<int>(model_.links.size()); }
  int sphere_count() const { return static_cast<int>(model_.spheres.size()); }

  // Link poses, sphere centres and the contact points of `fingers` for q [B][D].
  void forward(const double* q, int batch, const std::vector<int>& fingers,
               KinematicsState& state) const;

  // grad [B][T] (overwritten) = d_spheres · d(spheres)/dδ + d_contacts · d(contacts)/dδ at the
  // poses of the last `forward`. d_spheres [B][S][3] and d_contacts [B][m][3] may be null (zero).
  void backward(KinematicsState& state, const double* d_spheres, const double* d_contacts,
                double* grad) const;

  // d(point)/dδ [3][T] row-major at one pose q [D], for a point fixed on `link` at `local` [3]
  // (link frame). For users and tests; not for hot loops.
  void point_jacobian(const double* q, int link, const double* local, double* jacobian) const;

  // out [B][D] = q ⊕ delta for q [B][D], delta [B][T]; the quaternion is renormalized and the
  // joints clamped to their limits. `out` may be `q`.
  void retract(const double* q, const double* delta, int batch, double* out) const;

  // Clamps the joints of q [B][D] into their limits, in place.
  void clamp_joints(double* q, int batch) const;

  // L1 joint limit violation per pose, sum_j max(0, lower_j - q_j) + max(0, q_j - upper_j),
  // into violation [B]; its gradient in tangent coordinates into grad [B][T] (nullable).
  void joint_limit_violation(const double* q, int batch, double* violation, double* grad) const;

  // The root pose q_root [7] (translation, quaternion w x y z) that puts the palm frame at
  // (palm_rotation [9] row-major, palm_position [3]) in the object frame when the joints are
  // `joints` [n] (null: the seed). As BODex's hand_pose_transfer.
  void root_pose_for_palm(const double* palm_rotation, const double* palm_position,
                          const double* joints, double* q_root) const;

 // The flattened tables that kinematics_loops.h runs on (for the CUDA twin too).
  const std::vector<kin::JointRow<double>>& joint_rows() const { return joints_; }
  const std::vector<kin::TermRow<double>>& term_rows() const { return terms_; }
  const std::vector<kin::PointRow<double>>& sphere_rows() const { return spheres_; }
  std::vector<kin::PointRow<double>> finger_rows(const std::vector<int>& fingers) const;
  const std::vector<double>& lower_limits() const { return lower_; }
  const std::vector<double>& upper_limits() const { return upper_; }

 private:
  kin::Tables<double> tables() const {
    return {joints_.data(), static_cast<int>(joints_.size()), terms_.data(), dof_count(),
            lower_.data(), upper_.data()};
  }

  HandModel model_;
  std::vector<kin::JointRow<double>> joints_;
  std::vector<kin::TermRow<double>> terms_;
  std::vector<kin::PointRow<double>> spheres_;
  std::vector<double> lower_, upper_;
};

// The tables of `kinematics` (with the contact points of `fingers`) in precision T, on the
// host: what the CUDA twin uploads, and what tests run the float path of
// kinematics_loops.h on.
template <class T>
struct TablesIn {
  std::vector<kin::JointRow<T>> joints;
  std::vector<kin::TermRow<T>> terms;
  std::vector<kin::PointRow<T>> spheres, contacts;
  std::vector<T> lower, upper, radii;
  int dofs = 0;
  kin::Tables<T> view() const {
    return {joints.data(), static_cast<int>(joints.size()), terms.data(), dofs, lower.data(), upper.data()};
  }
};

template <class T>
TablesIn<T> tables_in(const Kinematics& kinematics, const std::vector<int>& fingers) {
  TablesIn<T> t;
  t.joints = kin::convert_all<T>(kinematics.joint_rows());
  t.terms = kin::convert_all<T>(kinematics.term_rows());
  t.spheres = kin::convert_all<T>(kinematics.sphere_rows());
  t.contacts = kin::convert_all<T>(kinematics.finger_rows(fingers));
  t.lower.assign(kinematics.lower_limits().begin(), kinematics.lower_limits().end());
  t.upper.assign(kinematics.upper_limits().begin(), kinematics.upper_limits().end());
  for (const CollisionSphere& s : kinematics.model().spheres) t.radii.push_back(static_cast<T>(s.radius));
  t.dofs = kinematics.dof_count();
  return t;
}

}  // namespace dexwrench
