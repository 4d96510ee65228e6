#include "annealing.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "dexwrench/error.h"
#include "dexwrench/random.h"
#include "metropolis_draw.h"

namespace dexwrench {
namespace {

constexpr std::int64_t kMaxCount = 10'000'000;

}  // namespace

std::vector<ConfigKey> Annealing::keys() {
  const AnnealingOptions d;
  return {
      int_key("iterations", d.iterations, 0, kMaxCount, "steps (DexGraspNet's n_iter)"),
      number_key("step_size", d.step_size, 0, 10, "initial step size (step_size)"),
      int_key("step_period", d.step_period, 1, kMaxCount, "steps between step size decays (stepsize_period)"),
      number_key("temperature", d.temperature, 0, 1e9, "initial temperature (starting_temperature)"),
      number_key("decay", d.decay, 0.01, 1, "decay of the temperature and the step size (temperature_decay)"),
      int_key("annealing_period", d.annealing_period, 1, kMaxCount, "steps between temperature decays (annealing_period)"),
      number_key("mu", d.mu, 0, 1, "weight of the new squared gradient in the running mean (mu, '1 - decay rate')"),
      number_key("epsilon", d.epsilon, 0, 1, "added to the running mean's root before dividing"),
      int_key("seed", 0, 0, 1'000'000'000, "seed of the Metropolis draws and of the problem's proposals"),
  };
}

Annealing::Annealing(const Config& config) {
  options_.iterations = config.integer("iterations");
  options_.step_size = config.number("step_size");
  options_.step_period = config.integer("step_period");
  options_.temperature = config.number("temperature");
  options_.decay = config.number("decay");
  options_.annealing_period = config.integer("annealing_period");
  options_.mu = config.number("mu");
  options_.epsilon = config.number("epsilon");
  options_.seed = static_cast<std::uint64_t>(config.integer("seed"));
}

#ifdef DEXWRENCH_WITH_CUDA
bool Annealing::has_cuda() const { return true; }
#else
bool Annealing::has_cuda() const { return false; }
OptimizerReport minimize_annealing_cuda(const AnnealingOptions&, DeviceBatchProblem&, float*, const ProgressCallback&) {
  throw Error("optimizer.annealing: this dexwrench was built without CUDA");
}
#endif

OptimizerReport Annealing::minimize_cuda(DeviceBatchProblem& problem, float* q,
                                         const ProgressCallback& on_progress) const {
  int total = 0;
  for (const TangentGroup& group : problem.tangent_groups()) total += group.size;
  require(problem.batch() >= 0 && problem.ambient_dim() > 0 && total == problem.tangent_dim(),
          "optimizer.annealing (cuda): the problem's tangent groups sum to " + std::to_string(total) +
              ", its tangent dim is " + std::to_string(problem.tangent_dim()));
  return minimize_annealing_cuda(options_, problem, q, on_progress);
}

OptimizerReport Annealing::minimize(BatchProblem& problem, double* q, const ProgressCallback& on_progress) const {
  checked_tangent_groups(problem);
  const AnnealingOptions& o = options_;
  const std::int64_t B = problem.batch();
  const int D = problem.ambient_dim(), T = problem.tangent_dim();
  Resampling* resampling = problem.resampling();
  OptimizerReport report;
  std::vector<double> cost(B), grad(B * T), new_q(B * D), new_cost(B), new_grad(B * T), delta(B * T);
  std::vector<double> ema(T, 0.0);
  std::vector<unsigned char> accept(B);
  problem.evaluate(q, cost.data(), grad.data(), nullptr);
  report.evaluations += B;
  report.calls += 1;
  report.mean_cost.push_back(mean_of(cost));
  std::int64_t accepted = 0;
  for (std::int64_t t = 0; t < o.iterations; ++t) {
    // try_step: the step size of step t, the running mean of the batch's mean squared
    // gradient, q - s g / (sqrt(ema) + eps), and new random state.
    const double s = annealing_schedule(o.step_size, o.decay, t, o.step_period);
    for (int k = 0; k < T; ++k) {
      double mean = 0;
      for (std::int64_t b = 0; b < B; ++b) mean += grad[b * T + k] * grad[b * T + k];
      mean = B > 0 ? mean / static_cast<double>(B) : 0.0;
      ema[k] = o.mu * mean + (1 - o.mu) * ema[k];
    }
    for (std::int64_t b = 0; b < B; ++b)
      for (int k = 0; k < T; ++k) delta[b * T + k] = -s * grad[b * T + k] / (std::sqrt(ema[k]) + o.epsilon);
    problem.retract(q, delta.data(), new_q.data(), B);
    if (resampling) resampling->propose(mix_seed(o.seed, static_cast<std::uint64_t>(t)), B);
    problem.evaluate(new_q.data(), new_cost.data(), new_grad.data(), nullptr);
    report.evaluations += B;
    report.calls += 1;
    // accept_step: the temperature after the step counter's increment; a pose moves when
    // u < exp((E - E_new) / temperature) (a non-finite E_new never does).
    const double temperature = annealing_schedule(o.temperature, o.decay, t + 1, o.annealing_period);
    for (std::int64_t b = 0; b < B; ++b) {
      const bool ok = metropolis_accepts(cost[b], new_cost[b], temperature, metropolis_uniform(o.seed, t, b));
      accept[b] = ok ? 1 : 0;
      if (!ok) continue;
      ++accepted;
      cost[b] = new_cost[b];
      std::copy_n(&new_q[b * D], D, &q[b * D]);
      std::copy_n(&new_grad[b * T], T, &grad[b * T]);
    }
    if (resampling) resampling->settle(accept.data(), B);
    report.mean_cost.push_back(mean_of(cost));
    report.iterations = t + 1;
    if (on_progress && ((t + 1) % 10 == 0 || t + 1 == o.iterations))
      on_progress({t + 1, o.iterations, report.mean_cost.back(), q, nullptr});
  }
  report.tally(Termination::kIterationLimit, B);
  report.message = "annealing: " + std::to_string(o.iterations) + " steps, " +
                   std::to_string(accepted) + " of " + std::to_string(o.iterations * B) + " proposals accepted";
  return report;
}

}  // namespace dexwrench
