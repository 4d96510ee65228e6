// optimizer.@NAME@: normalized gradient descent with a step per pose that grows by 1.2 after
// a step that lowers the cost and halves after one that does not (which is undone). Replace
// minimize() with your method; `ctest` checks it.
#include "@NAME@.h"

#include <cmath>
#include <vector>

dexwrench::OptimizerReport @CLASS@::minimize(dexwrench::BatchProblem& problem, double* q,
                                              const dexwrench::ProgressCallback& on_progress) const {
  dexwrench::checked_tangent_groups(problem);
  const std::int64_t B = problem.batch();
  const int D = problem.ambient_dim(), T = problem.tangent_dim();
  dexwrench::OptimizerReport report;
  std::vector<double> cost(B), grad(B * T), delta(B * T), trial_q(B * D), trial_cost(B), step(B, step_);
  std::vector<unsigned char> all(B, 1);
  problem.evaluate(q, cost.data(), grad.data(), all.data());
  report.evaluations += B, report.calls += 1;
  report.mean_cost.push_back(dexwrench::mean_of(cost));
  for (std::int64_t it = 1; it <= iterations_; ++it) {
    for (std::int64_t b = 0; b < B; ++b) {  // a step of length step[b] against the gradient
      double norm = 0;
      for (int k = 0; k < T; ++k) norm += grad[b * T + k] * grad[b * T + k];
      norm = std::sqrt(norm) + 1e-300;
      for (int k = 0; k < T; ++k) delta[b * T + k] = -step[b] * grad[b * T + k] / norm;
    }
    problem.retract(q, delta.data(), trial_q.data(), B);
    problem.evaluate(trial_q.data(), trial_cost.data(), nullptr, all.data());
    for (std::int64_t b = 0; b < B; ++b) {
      const bool better = trial_cost[b] < cost[b];
      step[b] *= better ? 1.2 : 0.5;
      if (!better) continue;
      std::copy(&trial_q[b * D], &trial_q[(b + 1) * D], q + b * D);
      cost[b] = trial_cost[b];
    }
    problem.evaluate(q, cost.data(), grad.data(), all.data());
    report.evaluations += 2 * B, report.calls += 2;
    report.iterations = it;
    report.mean_cost.push_back(dexwrench::mean_of(cost));
    if (on_progress) on_progress({it, iterations_, report.mean_cost.back(), q});
  }
  // Why each pose stopped: a step shrunk to nothing has converged.
  for (std::int64_t b = 0; b < B; ++b)
    report.tally(step[b] < 1e-9 * step_ ? dexwrench::Termination::kConverged : dexwrench::Termination::kIterationLimit);
  report.message = std::to_string(report.iterations) + " iterations";
  return report;
}
