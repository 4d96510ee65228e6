#include "squeeze.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace dexwrench {
namespace {

using Vec = Eigen::Vector3d;

// Projection onto {lo <= d_i <= hi, sum d = total}: d_i = clamp(y_i - t) for the shift t
// found by bisection (the sum is monotone in t).
Eigen::VectorXd project(const Eigen::VectorXd& y, double lo, double hi, double total) {
  double a = y.minCoeff() - hi, b = y.maxCoeff() - lo;
  Eigen::VectorXd d(y.size());
  for (int it = 0; it < 60; ++it) {
    const double t = 0.5 * (a + b);
    d = (y.array() - t).min(hi).max(lo);
    (d.sum() > total ? a : b) = t;
  }
  return d;
}

}  // namespace

std::vector<double> balanced_depths(const std::vector<double>& g, const std::vector<double>& p, double mean,
                                    double lo, double hi) {
  const int k = static_cast<int>(p.size() / 3);
  if (k < 2) return std::vector<double>(k, mean);
  Vec c = Vec::Zero();
  for (int i = 0; i < k; ++i) c += Vec(&p[3 * i]) / k;
  double L = 0;
  for (int i = 0; i < k; ++i) L += (Vec(&p[3 * i]) - c).norm() / k;
  L = std::max(L, 1e-3);
  // W: the wrench of a unit depth at each finger, one column per finger.
  Eigen::MatrixXd W(6, k);
  for (int i = 0; i < k; ++i) {
    const Vec gi(&g[3 * i]);
    W.col(i) << gi, (Vec(&p[3 * i]) - c).cross(gi) / L;
  }
  // Projected gradient on |W d|^2 from equal depths; the step from the largest eigenvalue.
  const Eigen::MatrixXd H = W.transpose() * W;
  const double step = 1.0 / std::max(H.eigenvalues().real().maxCoeff(), 1e-12);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(k, mean);
  for (int it = 0; it < 500; ++it) d = project(d - step * (H * d), lo * mean, hi * mean, k * mean);
  return {d.data(), d.data() + k};
}

void squeeze_poses(const Kinematics& kin, const std::vector<int>& fingers, const std::vector<SurfacePoint>& queries,
                   const std::vector<double>& q, std::int64_t batch, const SqueezeSettings& settings,
                   std::vector<double>& pregrasp, std::vector<double>& squeeze) {
  const HandModel& hand = kin.model();
  const int D = kin.q_size(), T = kin.tangent_size(), n = kin.dof_count(), m = static_cast<int>(fingers.size());
  pregrasp = q;
  squeeze = q;
  std::vector<double> jac(3 * T);
  for (std::int64_t b = 0; b < batch; ++b) {
    // Per touching finger: the joint motion of a unit depth along the normal, and the force
    // it commands, taken as the normal itself (equal stiffness: weighting by the finger's
    // Cartesian stiffness kp (J J^T)^-1 did worse in MuJoCo, docs/evaluation.md).
    std::vector<Eigen::VectorXd> motion;
    std::vector<double> force, point;
    for (int i = 0; i < m; ++i) {
      const HandFinger& finger = hand.fingers[fingers[i]];
      const SurfacePoint& sp = queries[m * b + i];
      if (sp.distance - finger.radius > settings.touch_threshold) continue;
      kin.point_jacobian(&q[D * b], finger.link, finger.center.data(), jac.data());
      Eigen::MatrixXd J(3, n);
      for (int u = 0; u < 3; ++u)
        for (int j = 0; j < n; ++j) J(u, j) = jac[u * T + 6 + j];
      const Eigen::Matrix3d A = J * J.transpose() + 1e-4 * Eigen::Matrix3d::Identity();
      const Vec normal(sp.normal);
      motion.push_back(J.transpose() * A.ldlt().solve(normal));
      force.insert(force.end(), sp.normal, sp.normal + 3);
      point.insert(point.end(), sp.closest, sp.closest + 3);
    }
    const std::vector<double> depth = settings.balance ? balanced_depths(force, point, settings.depth)
                                                       : std::vector<double>(motion.size(), settings.depth);
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < motion.size(); ++i) dq += depth[i] * motion[i];
    for (int j = 0; j < n; ++j) {
      const double g = q[D * b + 7 + j];
      pregrasp[D * b + 7 + j] = std::clamp(g - dq[j], hand.dofs[j].lower, hand.dofs[j].upper);
      squeeze[D * b + 7 + j] = std::clamp(g + dq[j], hand.dofs[j].lower, hand.dofs[j].upper);
    }
  }
}

}  // namespace dexwrench
