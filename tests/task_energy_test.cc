// The task energies (Eq. 9 and Ablation 1) and epsilon_t, with the real contact models.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "contact_model_checks.h"
#include "dexwrench/task.h"
#include "pcf.h"
#include "sfc.h"

namespace dexwrench {
namespace {

using namespace dexwrench::testing;

void expect_energy_gradient(const ContactModel& model, const Friction& f, TaskDistance distance,
                            bool normalize, std::uint64_t seed) {
  const int m = 4;
  std::vector<double> p, n;
  sphere_contacts(m, seed, p, n, 0.04);
  const Directions u = sample_directions(100, seed + 1);
  const TaskWrenchSpace tws = make_tws({0, 0, 1, 0, 0, 0.5}, 30);
  const std::vector<double> t = tws_support_all(tws, u);
  const auto energy = [&](const std::vector<double>& x, std::vector<double>* grad) {
    std::vector<double> gp(3 * m), gn(3 * m);
    const double e = task_energy(model, f, u, t, distance, normalize, x.data(), x.data() + 3 * m, m,
                                 grad ? gp.data() : nullptr, grad ? gn.data() : nullptr);
    if (grad) {
      grad->assign(gp.begin(), gp.end());
      grad->insert(grad->end(), gn.begin(), gn.end());
    }
    return e;
  };
  std::vector<double> x = p;
  x.insert(x.end(), n.begin(), n.end());
  const GradientCheck check = check_gradient(energy, x, 1e-8, 1e-2);
  EXPECT_LT(check.max_rel_error, 1e-4) << "component " << check.worst << " analytic "
                                       << check.analytic[check.worst] << " numeric "
                                       << check.numeric[check.worst];
}

TEST(TaskEnergy, CosineGradientMatchesFiniteDifferences) {
  expect_energy_gradient(PcfModel(15 * M_PI / 180), {0.5}, TaskDistance::kCosine, true, 1);
  expect_energy_gradient(PcfModel(15 * M_PI / 180), {0.5}, TaskDistance::kCosine, false, 2);
  expect_energy_gradient(SfcModel(15 * M_PI / 180), {0.5, 0.2}, TaskDistance::kCosine, true, 3);
}

TEST(TaskEnergy, L2GradientMatchesFiniteDifferences) {
  expect_energy_gradient(PcfModel(15 * M_PI / 180), {0.5}, TaskDistance::kL2, true, 4);
  expect_energy_gradient(PcfModel(0), {0.3}, TaskDistance::kL2, true, 5);
}

// The cosine energy is bounded by -K (perfect alignment) and reaches lower values for a
// grasp that can push along w_t than for one that cannot.
TEST(TaskEnergy, PrefersContactsThatCanApplyTheTaskWrench) {
  const PcfModel model(15 * M_PI / 180);
  const Directions u = sample_directions(500, 9);
  const TaskWrenchSpace up = make_tws({0, 0, 1, 0, 0, 0}, 15);
  const std::vector<double> t = tws_support_all(up, u);
  // Two fingers under the object push up (+z), or two fingers on top push down.
  const std::vector<double> below = {0.02, 0, -0.03, -0.02, 0, -0.03}, n_up = {0, 0, 1, 0, 0, 1};
  const std::vector<double> above = {0.02, 0, 0.03, -0.02, 0, 0.03}, n_down = {0, 0, -1, 0, 0, -1};
  const double e_good = task_energy(model, {0.5}, u, t, TaskDistance::kCosine, true, below.data(), n_up.data(), 2, nullptr, nullptr);
  const double e_bad = task_energy(model, {0.5}, u, t, TaskDistance::kCosine, true, above.data(), n_down.data(), 2, nullptr, nullptr);
  EXPECT_LT(e_good, e_bad);
  EXPECT_GE(e_good, -500.0);
}

// epsilon_t: zero when a TWS direction is outside the GWS, positive when covered, and
// with gamma = pi close to epsilon (the inscribed radius).
TEST(EpsilonT, ZeroWhenUncoveredPositiveWhenCovered) {
  const PcfModel model(0);
  const Directions u = sample_directions(20000, 10);
  // Two fingers under the object: can push up, cannot pull down.
  const std::vector<double> p = {0.02, 0, -0.03, -0.02, 0, -0.03}, n = {0, 0, 1, 0, 0, 1};
  const GwsSamples s = estimate_gws(model, {0.5}, u, p.data(), n.data(), 2, true);
  EXPECT_GT(epsilon_t(s.points.data(), u, make_tws({0, 0, 1, 0, 0, 0}, 5)), 0.1);
  EXPECT_EQ(epsilon_t(s.points.data(), u, make_tws({0, 0, -1, 0, 0, 0}, 5)), 0.0);
  // A force-closure grasp: epsilon_t with the whole sphere against min |w|.
  std::vector<double> q, m;
  sphere_contacts(6, 12, q, m, 0.05);
  const GwsSamples fc = estimate_gws(model, {1.0}, u, q.data(), m.data(), 6, true);
  const double eps_t = epsilon_t(fc.points.data(), u, make_tws({1, 0, 0, 0, 0, 0}, 180));
  ASSERT_GT(fc.epsilon, 0.0);
  EXPECT_NEAR(eps_t, fc.epsilon, 0.25 * fc.epsilon);
}

// epsilon_t takes each u_k's best TWS direction in closed form (tws_reach): it is the
// limit of bounding rho along sampled cap directions t, min over t of min over u_k.t > 0 of
// h_k / (u_k.t). Against that bound by brute force: never above it, and close to it on a
// narrow cap (5,000 sampled t: within 5 %; that bound still lies 0.8-2.6 % above here), and
// tws_reach is at least u.t for every sampled t and attained by a unit t in the cap.
// gamma = pi: min_k h_k; gamma = 0: the bound along w_t.
TEST(EpsilonT, IsTheLimitOfBoundsAlongSampledTaskDirections) {
  const PcfModel model(0);
  const Directions u = sample_directions(3000, 4);
  const std::int64_t K = u.count;
  const auto h_of = [&](const float* w, std::int64_t k) {
    double s = 0;
    for (int j = 0; j < 6; ++j) s += double(u.values[j * K + k]) * w[j * K + k];
    return std::max(0.0, s);
  };
  const auto sampled_bound = [&](const float* w, const std::vector<double>& cap) {
    double best = INFINITY;
    for (std::size_t c = 0; c < cap.size() / 6; ++c)
      for (std::int64_t k = 0; k < K; ++k) {
        double ut = 0;
        for (int j = 0; j < 6; ++j) ut += double(u.values[j * K + k]) * cap[6 * c + j];
        if (ut > 1e-9) best = std::min(best, h_of(w, k) / ut);
      }
    return std::isfinite(best) ? best : 0.0;
  };
  std::vector<double> p, n;
  sphere_contacts(5, 3, p, n, 0.04);
  const std::vector<double> below = {0.02, 0, -0.03, -0.02, 0, -0.03}, up = {0, 0, 1, 0, 0, 1};
  int positive = 0;
  for (const double gamma : {10.0, 90.0, 120.0, 180.0}) {
    const TaskWrenchSpace tws = make_tws({0.3, 0.1, 1, 0, 0.2, 0}, gamma);
    const std::vector<double> cap = sample_cap(tws, 5000, 7);
    // tws_reach is the largest u.t over the cap.
    for (std::int64_t k = 0; k < 50; ++k) {
      double uk[6], most = -INFINITY;
      for (int j = 0; j < 6; ++j) uk[j] = u.values[j * K + k];
      for (std::size_t c = 0; c < cap.size() / 6; ++c) {
        double ut = 0;
        for (int j = 0; j < 6; ++j) ut += uk[j] * cap[6 * c + j];
        most = std::max(most, ut);
      }
      const double reach = tws_reach(tws, uk);
      EXPECT_GE(reach, most - 1e-12) << "gamma " << gamma << " k " << k;
      // ... and attained: by u itself inside the cap, else by the unit rim point tws_support.
      double t[6], tt = 0, ut = 0, tw = 0;
      tws_support(tws, uk, t);
      for (int j = 0; j < 6; ++j) tt += t[j] * t[j], ut += uk[j] * t[j], tw += t[j] * tws.w[j];
      EXPECT_NEAR(tt, 1.0, 1e-9);
      EXPECT_GE(tw, std::cos(tws.gamma) - 1e-9);
      const double len = std::sqrt(uk[0] * uk[0] + uk[1] * uk[1] + uk[2] * uk[2] + uk[3] * uk[3] + uk[4] * uk[4] +
                                   uk[5] * uk[5]);
      EXPECT_NEAR(reach, ut / len, 1e-12);
      // Exactly 1 inside the cap; its gradient against central differences.
      double uw = 0;
      for (int j = 0; j < 6; ++j) uw += uk[j] * tws.w[j];
      if (uw / len >= std::cos(tws.gamma)) EXPECT_EQ(reach, 1.0);
      double grad[6];
      tws_reach(tws, uk, grad);
      for (int j = 0; j < 6; ++j) {
        double up[6], down[6];
        std::copy(uk, uk + 6, up), std::copy(uk, uk + 6, down);
        up[j] += 1e-6, down[j] -= 1e-6;
        EXPECT_NEAR(grad[j], (tws_reach(tws, up) - tws_reach(tws, down)) / 2e-6, 1e-5) << "gamma " << gamma << " k " << k;
      }
    }
    for (const double mu : {0.3, 1.0}) {
      const TaskEpsilon prepared(u, tws);
      for (const GwsSamples& s : {estimate_gws(model, {mu}, u, p.data(), n.data(), 5, true),
                                  estimate_gws(model, {mu}, u, below.data(), up.data(), 2, true)}) {
        const double value = prepared(s.points.data());
        EXPECT_EQ(epsilon_t(s.points.data(), u, tws), value);
        const double bound = sampled_bound(s.points.data(), cap);
        EXPECT_LE(value, bound + 1e-12) << "gamma " << gamma << " mu " << mu;
        if (gamma == 10.0) {
          EXPECT_GE(value, 0.95 * bound) << "mu " << mu;
          if (value > 0)
            std::printf("gamma 10, mu %.1f: eps_t %.5f, the bound along 5,000 sampled t %.5f (+%.2f %%)\n", mu, value,
                        bound, 100 * (bound / value - 1));
        }
        positive += value > 0;
        if (gamma == 180.0) {
          double lowest = INFINITY;
          for (std::int64_t k = 0; k < K; ++k) lowest = std::min(lowest, h_of(s.points.data(), k));
          EXPECT_DOUBLE_EQ(value, lowest);
        }
      }
    }
  }
  EXPECT_GE(positive, 3);  // the cases are not all zero
  // gamma = 0: the one direction w_t, rho(w_t) <= h_k / (u_k.w_t) for every u_k.
  const TaskWrenchSpace axis = make_tws({0, 0, 1, 0, 0, 0}, 0);
  const GwsSamples s = estimate_gws(model, {0.5}, u, p.data(), n.data(), 5, true);
  const double along_axis = sampled_bound(s.points.data(), {0, 0, 1, 0, 0, 0});
  ASSERT_GT(along_axis, 0.0);
  EXPECT_NEAR(epsilon_t(s.points.data(), u, axis), along_axis, 1e-6 * along_axis);  // |u_k| = 1 in float
}

}  // namespace
}  // namespace dexwrench
