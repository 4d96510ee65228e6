#include "squeeze.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

#include "dexwrench/parallel.h"
#include "exact_iteration.h"

namespace dexwrench {
namespace {

using Vec = Eigen::Vector3d;
using At = Eigen::Map<const Eigen::Vector3d>;  // three doubles of a flat array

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

// The points' centroid c and their mean distance L from it (at least 1 mm): torques about c
// divided by L weigh like forces in the net wrenches below. p [k][3].
std::pair<Vec, double> torque_frame(const std::vector<double>& p) {
  const int k = static_cast<int>(p.size() / 3);
  Vec c = Vec::Zero();
  for (int i = 0; i < k; ++i) c += At(&p[3 * i]) / k;
  double L = 0;
  for (int i = 0; i < k; ++i) L += (At(&p[3 * i]) - c).norm() / k;
  return {c, std::max(L, 1e-3)};
}

}  // namespace

std::vector<double> balanced_depths(const std::vector<double>& g, const std::vector<double>& p, double mean,
                                    double lo, double hi) {
  const int k = static_cast<int>(p.size() / 3);
  if (k < 2) return std::vector<double>(k, mean);
  const auto [c, L] = torque_frame(p);
  // W: the wrench of a unit depth at each finger, one column per finger.
  Eigen::MatrixXd W(6, k);
  for (int i = 0; i < k; ++i) {
    const At gi(&g[3 * i]);
    W.col(i) << gi, (At(&p[3 * i]) - c).cross(gi) / L;
  }
  // Projected gradient on |W d|^2 from equal depths; the step from the largest eigenvalue.
  const Eigen::MatrixXd H = W.transpose() * W;
  const double step = 1.0 / std::max(H.eigenvalues().real().maxCoeff(), 1e-12);
  const Eigen::VectorXd d = iterate_exactly(Eigen::VectorXd::Constant(k, mean), 500, [&](const Eigen::VectorXd& d) {
    return project(d - step * (H * d), lo * mean, hi * mean, k * mean);
  });
  return {d.data(), d.data() + k};
}

std::vector<double> balanced_forces(const std::vector<double>& n, const std::vector<double>& p, double mean,
                                    double mu, double lo, double hi) {
  const int k = static_cast<int>(p.size() / 3);
  std::vector<double> f(3 * k);
  const std::vector<double> a0 = balanced_depths(n, p, mean, lo, hi);
  for (int i = 0; i < k; ++i)
    for (int c = 0; c < 3; ++c) f[3 * i + c] = a0[i] * n[3 * i + c];
  if (k < 2 || mu <= 0) return f;
  const auto [c, L] = torque_frame(p);
  // Unknowns x = [f_1; ...; f_k]; the net wrench is G x with G_i = [I; [p_i - c]x / L].
  Eigen::MatrixXd G(6, 3 * k);
  for (int i = 0; i < k; ++i) {
    const Vec r = (At(&p[3 * i]) - c) / L;
    Eigen::Matrix3d cross;
    cross << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    G.block<3, 3>(0, 3 * i).setIdentity();
    G.block<3, 3>(3, 3 * i) = cross;
  }
  const Eigen::MatrixXd H = G.transpose() * G;
  const double step = 1.0 / std::max(H.eigenvalues().real().maxCoeff(), 1e-12);
  Eigen::VectorXd a(k);
  const Eigen::VectorXd x =
      iterate_exactly(Eigen::Map<const Eigen::VectorXd>(f.data(), 3 * k), 500, [&](Eigen::VectorXd x) {
        x -= step * (H * x);
        // Projection (approximate, one pass each): normal parts onto the bounded simplex,
        // tangential parts into the friction cone of their normal part.
        for (int i = 0; i < k; ++i) a[i] = x.segment<3>(3 * i).dot(At(&n[3 * i]));
        a = project(a, lo * mean, hi * mean, k * mean);
        for (int i = 0; i < k; ++i) {
          const At ni(&n[3 * i]);
          Vec t = x.segment<3>(3 * i) - x.segment<3>(3 * i).dot(ni) * ni;
          if (t.norm() > mu * a[i]) t *= mu * a[i] / t.norm();
          x.segment<3>(3 * i) = a[i] * ni + t;
        }
        return x;
      });
  return {x.data(), x.data() + 3 * k};
}

// The normalized net wrench |sum_i [f_i; (p_i - c) x f_i / L]| / (k mean) of forces f [k][3]
// at points p [k][3].
double relative_net_wrench(const std::vector<double>& f, const std::vector<double>& p, double mean) {
  const int k = static_cast<int>(p.size() / 3);
  const auto [c, L] = torque_frame(p);
  Vec force = Vec::Zero(), torque = Vec::Zero();
  for (int i = 0; i < k; ++i) {
    force += At(&f[3 * i]);
    torque += (At(&p[3 * i]) - c).cross(At(&f[3 * i])) / L;
  }
  return std::sqrt(force.squaredNorm() + torque.squaredNorm()) / (k * mean);
}

void squeeze_poses(const Kinematics& kin, const std::vector<int>& fingers, const std::vector<SurfacePoint>& queries,
                   const std::vector<double>& q, std::int64_t batch, const SqueezeSettings& settings,
                   std::vector<double>& pregrasp, std::vector<double>& squeeze, std::vector<double>* imbalance) {
  const HandModel& hand = kin.model();
  const int D = kin.q_size(), T = kin.tangent_size(), n = kin.dof_count(), m = static_cast<int>(fingers.size());
  pregrasp = q;
  squeeze = q;
  if (imbalance) imbalance->assign(batch, 1.0);
  // Poses in parallel: each has its own Jacobians and solves.
  parallel_for(batch, [&](std::int64_t b) {
    std::vector<double> jac(3 * T);
    // Per touching finger: its contact point's Jacobian J (joints only), the inward normal
    // and the point on the surface.
    std::vector<Eigen::MatrixXd> jacobians;
    std::vector<double> normals, points;
    for (int i = 0; i < m; ++i) {
      const HandFinger& finger = hand.fingers[fingers[i]];
      const SurfacePoint& sp = queries[m * b + i];
      if (sp.distance - finger.radius > settings.touch_threshold) continue;
      kin.point_jacobian(&q[D * b], finger.link, finger.center.data(), jac.data());
      Eigen::MatrixXd J(3, n);
      for (int u = 0; u < 3; ++u)
        for (int j = 0; j < n; ++j) J(u, j) = jac[u * T + 6 + j];
      jacobians.push_back(std::move(J));
      normals.insert(normals.end(), sp.normal, sp.normal + 3);
      points.insert(points.end(), sp.closest, sp.closest + 3);
    }
    const std::size_t k = jacobians.size();
    // Pregrasp (and the depth-based squeeze): the fingertip moves along the normal, by
    // damped least squares on J.
    const auto along_normal = [&](const std::vector<double>& depth) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
      for (std::size_t i = 0; i < k; ++i) {
        const Eigen::MatrixXd& J = jacobians[i];
        const Eigen::Matrix3d A = J * J.transpose() + 1e-4 * Eigen::Matrix3d::Identity();
        dq += depth[i] * (J.transpose() * A.ldlt().solve(At(&normals[3 * i])));
      }
      return dq;
    };
    const Eigen::VectorXd back = along_normal(std::vector<double>(k, settings.depth));
    Eigen::VectorXd press;
    if (settings.force > 0) {
      // Force-based: a servo of gain kp that the object holds at the contact settles where
      // kp (q_cmd - q) = J^T f, so commanding q + J^T f / kp makes each finger press with
      // exactly f_i. The f_i cancel on the object (balanced_forces) where the grasp allows.
      std::vector<double> f(normals.size());
      if (settings.balance && k >= 2) f = balanced_forces(normals, points, settings.force, settings.mu);
      else
        for (std::size_t i = 0; i < normals.size(); ++i) f[i] = settings.force * normals[i];
      press = Eigen::VectorXd::Zero(n);
      for (std::size_t i = 0; i < k; ++i) press += jacobians[i].transpose() * At(&f[3 * i]) / settings.kp;
      if (imbalance && k >= 2) (*imbalance)[b] = relative_net_wrench(f, points, settings.force);
    } else {
      // Depth-based: per-finger depths whose forces, taken as proportional to depth along the
      // normal (equal stiffness), cancel.
      const std::vector<double> depth = settings.balance ? balanced_depths(normals, points, settings.depth)
                                                         : std::vector<double>(k, settings.depth);
      press = along_normal(depth);
      if (imbalance && k >= 2) {
        std::vector<double> f(normals.size());
        for (std::size_t i = 0; i < normals.size(); ++i) f[i] = depth[i / 3] * normals[i];
        (*imbalance)[b] = relative_net_wrench(f, points, settings.depth);
      }
    }
    for (int j = 0; j < n; ++j) {
      const double g = q[D * b + 7 + j];
      pregrasp[D * b + 7 + j] = std::clamp(g - back[j], hand.dofs[j].lower, hand.dofs[j].upper);
      squeeze[D * b + 7 + j] = std::clamp(g + press[j], hand.dofs[j].lower, hand.dofs[j].upper);
    }
  });
}

}  // namespace dexwrench
