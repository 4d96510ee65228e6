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

}  // namespace
}  // namespace dexwrench
