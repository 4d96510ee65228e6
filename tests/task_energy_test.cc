// The task energies (Eq. 9 and Ablation 1) and epsilon_t, with the real contact models.
#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_GT(epsilon_t(s.points.data(), u, make_tws({0, 0, 1, 0, 0, 0}, 5), 200, 1), 0.1);
  EXPECT_EQ(epsilon_t(s.points.data(), u, make_tws({0, 0, -1, 0, 0, 0}, 5), 200, 1), 0.0);
  // A force-closure grasp: epsilon_t with the whole sphere against min |w|.
  std::vector<double> q, m;
  sphere_contacts(6, 12, q, m, 0.05);
  const GwsSamples fc = estimate_gws(model, {1.0}, u, q.data(), m.data(), 6, true);
  const double eps_t = epsilon_t(fc.points.data(), u, make_tws({1, 0, 0, 0, 0, 0}, 180), 2000, 2);
  ASSERT_GT(fc.epsilon, 0.0);
  EXPECT_NEAR(eps_t, fc.epsilon, 0.25 * fc.epsilon);
}

// TaskEpsilon stops early along each cap direction; its value is the full minimum's, bit for
// bit, on grasps that cover the cap, grasps that do not, and a narrow and a wide cap.
TEST(EpsilonT, PreparedEqualsTheFullMinimum) {
  const PcfModel model(0);
  const Directions u = sample_directions(3000, 4);
  const auto full = [&](const float* w, const TaskWrenchSpace& tws, std::int64_t C, std::uint64_t seed) {
    const std::int64_t K = u.count;
    const std::vector<double> cap = sample_cap(tws, C, seed);
    double best = INFINITY;
    for (std::int64_t c = 0; c < C; ++c) {
      double bound = INFINITY;
      for (std::int64_t k = 0; k < K; ++k) {
        double s = 0, ut = 0;
        for (int j = 0; j < 6; ++j) s += double(u.values[j * K + k]) * w[j * K + k];
        for (int j = 0; j < 6; ++j) ut += double(u.values[j * K + k]) * cap[6 * c + j];
        if (ut > 1e-9) bound = std::min(bound, std::max(0.0, s) / ut);
      }
      best = std::min(best, bound);
    }
    return std::isfinite(best) ? best : 0.0;
  };
  std::vector<double> p, n;
  sphere_contacts(5, 3, p, n, 0.04);
  const std::vector<double> below = {0.02, 0, -0.03, -0.02, 0, -0.03}, up = {0, 0, 1, 0, 0, 1};
  int positive = 0;
  for (const double gamma : {10.0, 90.0, 180.0}) {
    for (const double mu : {0.3, 1.0}) {
      const TaskWrenchSpace tws = make_tws({0.3, 0.1, 1, 0, 0.2, 0}, gamma);
      const TaskEpsilon prepared(u, tws, 150, 7);
      for (const GwsSamples& s : {estimate_gws(model, {mu}, u, p.data(), n.data(), 5, true),
                                  estimate_gws(model, {mu}, u, below.data(), up.data(), 2, true)}) {
        const double expected = full(s.points.data(), tws, 150, 7);
        EXPECT_EQ(prepared(s.points.data()), expected) << "gamma " << gamma << " mu " << mu;
        EXPECT_EQ(epsilon_t(s.points.data(), u, tws, 150, 7), expected);
        positive += expected > 0;
      }
    }
  }
  EXPECT_GE(positive, 6);  // the cases are not all zero
}

}  // namespace
}  // namespace dexwrench
