// Smooth problems with known minima for the optimizer tests (greedy_gd, ceres, nlopt).
// They live here because greedy_gd always builds; the other folders' tests include it.
//
//   ShiftedQuadratics   R^n, f_b(x) = 1/2 sum_k w_k (x_k - c_bk)^2, weights 1..10
//   Rosenbrocks         R^2, f_b(x) = 100 (x1 - x0^2)^2 + (1 - x0)^2, minimum (1, 1)
//   PoseAlignment       q = [t(3), quaternion wxyz(4), joints(n)], T = 6 + n: the rigid
//                       motion mapping given points onto targets, joints pulled towards
//                       targets of which some lie beyond the joint limits [-1, 1]
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "dexwrench/optimizer.h"
#include "dexwrench/random.h"

namespace dexwrench::testing {

// A batch of Euclidean problems: D = T = n, retract is q + delta.
class EuclideanProblems : public BatchProblem {
 public:
  EuclideanProblems(std::int64_t batch, int n, std::vector<TangentGroup> groups = {})
      : batch_(batch), n_(n), groups_(std::move(groups)) {}
  // Cost of pose b at x [n]; its gradient into grad [n] when non-null.
  virtual double pose_cost(std::int64_t b, const double* x, double* grad) const = 0;

  std::int64_t batch() const override { return batch_; }
  int ambient_dim() const override { return n_; }
  int tangent_dim() const override { return n_; }
  void evaluate(const double* q, double* cost, double* grad, const unsigned char* active) override {
    for (std::int64_t b = 0; b < batch_; ++b) {
      if (active && !active[b]) continue;
      cost[b] = pose_cost(b, &q[b * n_], grad ? &grad[b * n_] : nullptr);
    }
  }
  void retract(const double* q, const double* delta, double* q_out,
               std::int64_t count) const override {
    for (std::int64_t i = 0; i < count * n_; ++i) q_out[i] = q[i] + delta[i];
  }
  std::vector<TangentGroup> tangent_groups() const override {
    return groups_.empty() ? BatchProblem::tangent_groups() : groups_;
  }

 protected:
  std::int64_t batch_;
  int n_;
  std::vector<TangentGroup> groups_;
};

class ShiftedQuadratics final : public EuclideanProblems {
 public:
  ShiftedQuadratics(std::int64_t batch, int n, std::uint64_t seed) : EuclideanProblems(batch, n) {
    Rng rng(seed);
    for (std::int64_t i = 0; i < batch * n; ++i) centre.push_back(2 * rng.uniform() - 1);
    for (std::int64_t i = 0; i < batch * n; ++i) start.push_back(2 * rng.uniform() - 1);
  }
  double pose_cost(std::int64_t b, const double* x, double* grad) const override {
    double f = 0;
    for (int k = 0; k < n_; ++k) {
      const double w = n_ > 1 ? 1.0 + 9.0 * k / (n_ - 1) : 1.0;
      const double r = x[k] - centre[b * n_ + k];
      f += 0.5 * w * r * r;
      if (grad) grad[k] = w * r;
    }
    return f;
  }
  // Largest |x - centre| over the batch.
  double error(const std::vector<double>& q) const {
    double e = 0;
    for (std::size_t i = 0; i < q.size(); ++i) e = std::max(e, std::abs(q[i] - centre[i]));
    return e;
  }
  std::vector<double> centre, start;  // [B][n]
};

class Rosenbrocks final : public EuclideanProblems {
 public:
  // Pose 0 starts at the classic (-1.2, 1); the others in [-2, 2]^2.
  Rosenbrocks(std::int64_t batch, std::uint64_t seed) : EuclideanProblems(batch, 2) {
    Rng rng(seed);
    start = {-1.2, 1.0};
    for (std::int64_t i = 2; i < 2 * batch; ++i) start.push_back(4 * rng.uniform() - 2);
  }
  double pose_cost(std::int64_t, const double* x, double* grad) const override {
    const double a = x[1] - x[0] * x[0], c = 1 - x[0];
    if (grad) {
      grad[0] = -400 * a * x[0] - 2 * c;
      grad[1] = 200 * a;
    }
    return 100 * a * a + c * c;
  }
  // Largest |x - (1, 1)| over the batch.
  static double error(const std::vector<double>& q) {
    double e = 0;
    for (const double x : q) e = std::max(e, std::abs(x - 1));
    return e;
  }
  std::vector<double> start;  // [B][2]
};

// Rigid alignment on the hand-pose manifold, with optional clamped joints.
class PoseAlignment final : public BatchProblem {
 public:
  static constexpr int kPoints = 4;
  static constexpr double kJointLimit = 1.0;
  static constexpr double kJointWeight = 0.01;

  PoseAlignment(std::int64_t batch, int joints, std::uint64_t seed)
      : batch_(batch), joints_(joints) {
    Rng rng(seed);
    const auto random_pose = [&](std::vector<double>& out) {
      for (int k = 0; k < 3; ++k) out.push_back(0.2 * rng.uniform() - 0.1);
      std::array<double, 4> w;
      double norm = 0;
      for (double& c : w) {
        c = rng.normal();
        norm += c * c;
      }
      for (double& c : w) out.push_back(c / std::sqrt(norm));
    };
    for (std::int64_t b = 0; b < batch; ++b) {
      random_pose(target);
      random_pose(start);
      for (int j = 0; j < joints; ++j) {
        target.push_back(3.0 * rng.uniform() - 1.5);  // some beyond the limits
        start.push_back(2.0 * rng.uniform() - 1.0);
      }
    }
    // Targets b_i = R* a_i + t*.
    for (std::int64_t b = 0; b < batch; ++b) {
      const double* p = &target[b * ambient_dim()];
      for (const auto& a : kBody) {
        const auto r = rotate(p + 3, a.data());
        for (int k = 0; k < 3; ++k) goal.push_back(r[k] + p[k]);
      }
    }
  }

  std::int64_t batch() const override { return batch_; }
  int ambient_dim() const override { return 7 + joints_; }
  int tangent_dim() const override { return 6 + joints_; }
  std::vector<TangentGroup> tangent_groups() const override {
    std::vector<TangentGroup> groups = {{TangentKind::kTranslation, 3}, {TangentKind::kRotation, 3}};
    if (joints_ > 0) groups.push_back({TangentKind::kJoints, joints_});
    return groups;
  }

  // cost = sum_i |R a_i + t - b_i|^2 + w sum_j (theta_j - theta*_j)^2; rotation gradient
  // for the body-frame perturbation R exp([d]x): 2 sum_i a_i x (R^T r_i).
  void evaluate(const double* q, double* cost, double* grad, const unsigned char* active) override {
    const int D = ambient_dim(), T = tangent_dim();
    for (std::int64_t b = 0; b < batch_; ++b) {
      if (active && !active[b]) continue;
      const double* x = &q[b * D];
      double f = 0, gt[3] = {0, 0, 0}, gr[3] = {0, 0, 0};
      for (int i = 0; i < kPoints; ++i) {
        const auto ra = rotate(x + 3, kBody[i].data());
        double r[3];
        for (int k = 0; k < 3; ++k) r[k] = ra[k] + x[k] - goal[(b * kPoints + i) * 3 + k];
        f += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        const auto rl = rotate_inverse(x + 3, r);
        const double* a = kBody[i].data();
        const double c[3] = {a[1] * rl[2] - a[2] * rl[1], a[2] * rl[0] - a[0] * rl[2],
                             a[0] * rl[1] - a[1] * rl[0]};
        for (int k = 0; k < 3; ++k) {
          gt[k] += 2 * r[k];
          gr[k] += 2 * c[k];
        }
      }
      // Joints: the projected gradient, zero where the retract would clamp a descent step.
      for (int j = 0; j < joints_; ++j) {
        const double theta = x[7 + j], d = theta - target[b * D + 7 + j];
        f += kJointWeight * d * d;
        const double g = 2 * kJointWeight * d;
        const bool clamped = (theta >= kJointLimit && g < 0) || (theta <= -kJointLimit && g > 0);
        if (grad) grad[b * T + 6 + j] = clamped ? 0.0 : g;
      }
      cost[b] = f;
      if (grad) {
        for (int k = 0; k < 3; ++k) {
          grad[b * T + k] = gt[k];
          grad[b * T + 3 + k] = gr[k];
        }
      }
    }
  }

  // t + dt, quat ⊗ exp(dr) renormalized, joints clamped to [-1, 1].
  void retract(const double* q, const double* delta, double* q_out,
               std::int64_t count) const override {
    const int D = ambient_dim(), T = tangent_dim();
    for (std::int64_t b = 0; b < count; ++b) {
      const double* x = &q[b * D];
      const double* d = &delta[b * T];
      double* y = &q_out[b * D];
      for (int k = 0; k < 3; ++k) y[k] = x[k] + d[k];
      const double angle = std::sqrt(d[3] * d[3] + d[4] * d[4] + d[5] * d[5]);
      const double s = angle > 1e-12 ? std::sin(angle / 2) / angle : 0.5;
      const double e[4] = {std::cos(angle / 2), s * d[3], s * d[4], s * d[5]};
      const double* p = x + 3;
      double r[4] = {p[0] * e[0] - p[1] * e[1] - p[2] * e[2] - p[3] * e[3],
                     p[0] * e[1] + p[1] * e[0] + p[2] * e[3] - p[3] * e[2],
                     p[0] * e[2] - p[1] * e[3] + p[2] * e[0] + p[3] * e[1],
                     p[0] * e[3] + p[1] * e[2] - p[2] * e[1] + p[3] * e[0]};
      const double norm = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
      for (int k = 0; k < 4; ++k) y[3 + k] = r[k] / norm;
      for (int j = 0; j < joints_; ++j)
        y[7 + j] = std::clamp(x[7 + j] + d[6 + j], -kJointLimit, kJointLimit);
    }
  }

  // Largest error over the batch: translation (m), rotation angle (rad), joints (rad)
  // against the solution (targets with joints clamped to the limits).
  double error(const std::vector<double>& q) const {
    const int D = ambient_dim();
    double e = 0;
    for (std::int64_t b = 0; b < batch_; ++b) {
      const double* x = &q[b * D];
      const double* p = &target[b * D];
      for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(x[k] - p[k]));
      double dot = 0;
      for (int k = 0; k < 4; ++k) dot += x[3 + k] * p[3 + k];
      e = std::max(e, 2 * std::acos(std::min(1.0, std::abs(dot))));
      for (int j = 0; j < joints_; ++j)
        e = std::max(e, std::abs(x[7 + j] - std::clamp(p[7 + j], -kJointLimit, kJointLimit)));
    }
    return e;
  }

  std::vector<double> start, target;  // [B][D]
  std::vector<double> goal;           // [B][kPoints][3]

 private:
  // R(p) v for a unit quaternion p (wxyz).
  static std::array<double, 3> rotate(const double* p, const double* v) {
    const double w = p[0], x = p[1], y = p[2], z = p[3];
    return {(1 - 2 * (y * y + z * z)) * v[0] + 2 * (x * y - w * z) * v[1] + 2 * (x * z + w * y) * v[2],
            2 * (x * y + w * z) * v[0] + (1 - 2 * (x * x + z * z)) * v[1] + 2 * (y * z - w * x) * v[2],
            2 * (x * z - w * y) * v[0] + 2 * (y * z + w * x) * v[1] + (1 - 2 * (x * x + y * y)) * v[2]};
  }
  static std::array<double, 3> rotate_inverse(const double* p, const double* v) {
    const double conjugate[4] = {p[0], -p[1], -p[2], -p[3]};
    return rotate(conjugate, v);
  }

  // Points on the "hand" (metres), not coplanar.
  static constexpr std::array<std::array<double, 3>, kPoints> kBody = {
      {{0.10, 0.0, 0.0}, {0.0, 0.08, 0.0}, {0.0, 0.0, 0.06}, {-0.05, -0.04, 0.03}}};

  std::int64_t batch_;
  int joints_;
};

}  // namespace dexwrench::testing
