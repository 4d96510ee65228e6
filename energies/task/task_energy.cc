#include "task_energy.h"

#include <cmath>

namespace dexwrench {

void TaskEnergy::prepare(const SynthesisSetup& setup) {
  model_ = &setup.contact;
  friction_ = setup.friction;
  normalize_ = setup.normalize;
  model_->check(friction_);
  K_ = setup.directions.count;
  u_.assign(setup.directions.values.begin(), setup.directions.values.end());
  targets_ = tws_support_all(setup.tws, setup.directions);
}

void TaskEnergy::evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const {
  const int m = poses.contacts;
  const std::int64_t K = K_;
  // The active poses, packed, with their contacts in the normalized frame.
  std::vector<std::int64_t> rows;
  for (std::int64_t b = 0; b < poses.batch; ++b)
    if (poses.is_active(b)) rows.push_back(b);
  const std::int64_t A = static_cast<std::int64_t>(rows.size());
  std::vector<double> p(3 * m * A), n(3 * m * A), w(6 * K * A);
  for (std::int64_t a = 0; a < A; ++a) {
    const double* pb = poses.surface_points + 3 * m * rows[a];
    const Normalization frame = normalization_of(pb, m, normalize_);
    apply_normalization(frame, pb, m, &p[3 * m * a]);
    std::copy(poses.surface_normals + 3 * m * rows[a], poses.surface_normals + 3 * m * (rows[a] + 1), &n[3 * m * a]);
  }
  SupportArgs<double> args;
  args.batch = A;
  args.m = m;
  args.p = p.data();
  args.n = n.data();
  args.u = u_.data();
  args.K = K;
  args.w = w.data();
  model_->support(friction_, args);

  // Cost per pose and its adjoint with respect to every support point.
  std::vector<double> gw(gradient ? 6 * K * A : 0, 0.0);
#pragma omp parallel for schedule(static)
  for (std::int64_t a = 0; a < A; ++a) {
    const double* wa = &w[6 * K * a];
    double energy = 0;
    for (std::int64_t k = 0; k < K; ++k) {
      double wk[6], tk[6], len2 = 0, tw = 0;
      for (int j = 0; j < 6; ++j) {
        wk[j] = wa[j * K + k];
        tk[j] = targets_[j * K + k];
        len2 += wk[j] * wk[j];
        tw += tk[j] * wk[j];
      }
      if (distance_ == TaskDistance::kCosine) {
        // -cos(angle(t, w)); the zero vector contributes 0 and no gradient.
        if (len2 < 1e-24) continue;
        const double len = std::sqrt(len2), c = tw / len;
        energy -= c;
        if (gradient)
          for (int j = 0; j < 6; ++j) gw[6 * K * a + j * K + k] = -(tk[j] - c * wk[j] / len) / len;
      } else {
        for (int j = 0; j < 6; ++j) {
          energy += (wk[j] - tk[j]) * (wk[j] - tk[j]);
          if (gradient) gw[6 * K * a + j * K + k] = 2 * (wk[j] - tk[j]);
        }
      }
    }
    cost[rows[a]] = energy;
  }
  if (!gradient) return;

  // Back through the support mapping and the normalization of each pose.
  std::vector<double> gp(3 * m * A), gn(3 * m * A);
  SupportVjpArgs<double> vjp;
  vjp.forward = args;
  vjp.gw = gw.data();
  vjp.gp = gp.data();
  vjp.gn = gn.data();
  model_->support_vjp(friction_, vjp);
  std::vector<double> g(3 * m);
  for (std::int64_t a = 0; a < A; ++a) {
    const std::int64_t b = rows[a];
    normalization_vjp(poses.surface_points + 3 * m * b, m, normalize_, &gp[3 * m * a], g.data());
    for (int i = 0; i < 3 * m; ++i) {
      gradient->surface_points[3 * m * b + i] += g[i];
      gradient->surface_normals[3 * m * b + i] += gn[3 * m * a + i];
    }
  }
}

}  // namespace dexwrench
