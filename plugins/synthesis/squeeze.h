// Pregrasp and squeeze poses: what a position-controlled hand is commanded to in physics.
//
// Each touching finger's joints move (damped least squares on its contact point's
// Jacobian) so that the fingertip backs off (pregrasp) or presses in (squeeze) along the
// contact normal. With `balance`, the fingers' depths differ so that the forces the squeeze
// commands (taken as proportional to depth along the normal) cancel out on the object: a
// thumb that opposes three fingers must press about three times as deep. Without it, equal
// depths leave a net force that can throw the object before any load acts.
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
};

// q, pregrasp, squeeze [B][D]; queries [B][m] at q for the fingers `fingers` (indices into
// hand.fingers). Joints stay within their limits.
void squeeze_poses(const Kinematics& kinematics, const std::vector<int>& fingers,
                   const std::vector<SurfacePoint>& queries, const std::vector<double>& q, std::int64_t batch,
                   const SqueezeSettings& settings, std::vector<double>& pregrasp, std::vector<double>& squeeze);

// The depths (mean `mean`, each within [lo, hi] x mean) that minimize the net wrench of
// the forces f_i = d_i g_i applied at p_i: |sum_i d_i [g_i; (p_i - c) x g_i / L]|^2, with c
// the points' centroid and L their mean distance from it. g, p [k][3]. Exposed for tests.
std::vector<double> balanced_depths(const std::vector<double>& g, const std::vector<double>& p, double mean,
                                    double lo = 0.3, double hi = 3.0);

}  // namespace dexwrench
