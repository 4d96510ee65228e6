// Pregrasp and squeeze poses: what a position-controlled hand is commanded to in physics.
//
// Pregrasp: each touching finger's joints move (damped least squares on its contact
// point's Jacobian J) so that the fingertip backs off `depth` along the contact normal.
// Squeeze, two ways:
// - force-based (`force` > 0): contact forces f_i are chosen first (balanced_forces: normal
//   parts averaging `force`, friction within half the task's, net wrench least), then the
//   joints are commanded to q + sum_i J_i^T f_i / kp. A servo of gain kp that the object
//   holds at the contact settles where kp (q_cmd - q) = J^T f, so each finger presses with
//   exactly f_i, whatever its Cartesian stiffness.
// - depth-based: the fingertips press in along the normal by per-finger depths (balanced
//   under the assumption of equal stiffness). Each finger's Cartesian stiffness
//   (J K^-1 J^T)^-1 turns a depth along n into a force off n, so the forces do not cancel
//   and a deep squeeze throws the object (docs/evaluation.md).
// A pose whose forces cannot cancel (no force closure among the touching fingers) is
// reported by its relative net wrench (`imbalance`), which the synthesis' restarts use.
#pragma once

#include <cstdint>
#include <vector>

#include "dexwrench/geometry.h"
#include "dexwrench/kinematics.h"

namespace dexwrench {

struct SqueezeSettings {
  double depth = 0.005;            // m, mean fingertip travel along the normal
  double touch_threshold = 0.005;  // m, a finger farther from the surface does not move
  bool balance = true;             // depths that make the commanded forces cancel
  double force = 0;                // N, mean contact force the squeeze commands; 0: depth-based
  double kp = 5;                   // N m / rad, the position gain of the hand's joint actuators
  double mu = 0;                   // friction the balanced squeeze forces may use (0: along normals)
};

// q, pregrasp, squeeze [B][D]; queries [B][m] at q for the fingers `fingers` (indices into
// hand.fingers). Joints stay within their limits.
void squeeze_poses(const Kinematics& kinematics, const std::vector<int>& fingers,
                   const std::vector<SurfacePoint>& queries, const std::vector<double>& q, std::int64_t batch,
                   const SqueezeSettings& settings, std::vector<double>& pregrasp, std::vector<double>& squeeze,
                   std::vector<double>* imbalance = nullptr);

// The depths (mean `mean`, each within [lo, hi] x mean) that minimize the net wrench of
// the forces f_i = d_i g_i applied at p_i: |sum_i d_i [g_i; (p_i - c) x g_i / L]|^2, with c
// the points' centroid and L their mean distance from it. g, p [k][3]. Exposed for tests.
std::vector<double> balanced_depths(const std::vector<double>& g, const std::vector<double>& p, double mean,
                                    double lo = 0.3, double hi = 3.0);

// Contact forces f_i [k][3] whose net wrench is least (as balanced_depths), with normal parts
// n_i . f_i within [lo, hi] x mean summing to k x mean and tangential parts inside the friction
// cone of coefficient mu. n, p [k][3]. Exposed for tests.
std::vector<double> balanced_forces(const std::vector<double>& n, const std::vector<double>& p, double mean,
                                    double mu, double lo = 0.3, double hi = 3.0);

}  // namespace dexwrench
