#include "bodex_optimizer.h"

#include <cmath>
#include <string>

#include "dexwrench/error.h"
#include "dexwrench/optimizer_steps.h"

namespace dexwrench {

std::vector<double> bodex_base_steps(const std::vector<TangentGroup>& groups, const BodexOptions& o) {
  return steps_by_kind(groups, {o.step_translation, o.step_rotation, o.step_joints, o.step_other});
}

std::vector<ConfigKey> BodexOptimizer::keys() {
  const BodexOptions d;
  return {
      int_key("iterations", d.iterations, 1, 10'000'000,
              "evaluations, as BODex's n_iters: the first at the start, then one after each step"),
      number_key("step_translation", d.step_translation, 0, 10, "step of the translation group, metres (BODex 0.01 x 0.1)"),
      number_key("step_rotation", d.step_rotation, 0, 10,
                 "step of the rotation group, radians (BODex: 0.01 on the quaternion's coordinates)"),
      number_key("step_joints", d.step_joints, 0, 10, "step of each finger's joints, radians (BODex 0.1 x 0.1)"),
      number_key("step_other", d.step_other, 0, 1e6, "step of coordinates of other kinds (problems that are not hand poses)"),
      number_key("momentum", d.momentum, 0, 1, "buffer = (momentum * buffer + direction) / 2 (BODex: 0.9)"),
      bool_key("normalize", d.normalize, "unit gradient per tangent group (BODex normalize_grad)"),
      number_key("decay", d.decay, 0.01, 1, "step factor every decay_every iterations (BODex lr_decay_rate 0.95)"),
      int_key("decay_every", d.decay_every, 0, 10'000'000, "iterations between decays (BODex inner_iters 50; 0: never)"),
      bool_key("cuda_graph", d.cuda_graph, "CUDA backend: capture one iteration in a CUDA graph and replay it"),
  };
}

BodexOptimizer::BodexOptimizer(const Config& config) {
  options_.iterations = config.integer("iterations");
  options_.step_translation = config.number("step_translation");
  options_.step_rotation = config.number("step_rotation");
  options_.step_joints = config.number("step_joints");
  options_.step_other = config.number("step_other");
  options_.momentum = config.number("momentum");
  options_.normalize = config.boolean("normalize");
  options_.decay = config.number("decay");
  options_.decay_every = config.integer("decay_every");
  options_.cuda_graph = config.boolean("cuda_graph");
}

#ifdef DEXWRENCH_WITH_CUDA
bool BodexOptimizer::has_cuda() const { return true; }
#else
bool BodexOptimizer::has_cuda() const { return false; }
OptimizerReport minimize_bodex_cuda(const BodexOptions&, const std::vector<double>&, const std::vector<TangentGroup>&,
                                    DeviceBatchProblem&, float*, const ProgressCallback&) {
  throw Error("optimizer.bodex: this dexwrench was built without CUDA");
}
#endif

OptimizerReport BodexOptimizer::minimize_cuda(DeviceBatchProblem& problem, float* q,
                                              const ProgressCallback& on_progress) const {
  const std::vector<TangentGroup> groups = problem.tangent_groups();
  int total = 0;
  for (const TangentGroup& group : groups) total += group.size;
  require(total == problem.tangent_dim(), "optimizer.bodex: tangent groups do not tile the tangent space");
  return minimize_bodex_cuda(options_, bodex_base_steps(groups, options_), groups, problem, q, on_progress);
}

OptimizerReport BodexOptimizer::minimize(BatchProblem& problem, double* q, const ProgressCallback& on_progress) const {
  const BodexOptions& o = options_;
  const std::vector<TangentGroup> groups = checked_tangent_groups(problem);
  const std::int64_t B = problem.batch();
  const int D = problem.ambient_dim(), T = problem.tangent_dim();
  const std::vector<double> base = bodex_base_steps(groups, o);
  std::vector<double> cost(B), grad(B * T), buffer(B * T, 0.0), delta(B * T), next(B * D);

  OptimizerReport report;
  problem.evaluate(q, cost.data(), grad.data(), nullptr);
  report.evaluations += B;
  report.calls += 1;
  report.mean_cost.push_back(mean_of(cost));
  const std::int64_t steps = o.iterations - 1;
  for (std::int64_t k = 1; k <= steps; ++k) {
    // cuRobo decays after every decay_every of its iterations; its iteration k + 1 takes our
    // step k (its first iteration evaluates the start with a zero step).
    const double scale = o.decay_every > 0 ? std::pow(o.decay, static_cast<double>(k / o.decay_every)) : 1.0;
    for (std::int64_t b = 0; b < B; ++b) {
      int start = 0;
      for (const TangentGroup& group : groups) {
        double norm2 = 0;
        for (int j = start; j < start + group.size; ++j) norm2 += grad[b * T + j] * grad[b * T + j];
        const double unit = !o.normalize ? 1.0 : (norm2 > 0 ? 1.0 / std::sqrt(norm2) : 0.0);
        for (int j = start; j < start + group.size; ++j) {
          double& m = buffer[b * T + j];
          m = (o.momentum * m - unit * grad[b * T + j]) / 2;
          delta[b * T + j] = scale * base[j] * m;
        }
        start += group.size;
      }
    }
    problem.retract(q, delta.data(), next.data(), B);
    std::copy(next.begin(), next.end(), q);
    problem.evaluate(q, cost.data(), grad.data(), nullptr);
    report.evaluations += B;
    report.calls += 1;
    report.iterations = k;
    report.mean_cost.push_back(mean_of(cost));
    if (on_progress) on_progress({k, steps, report.mean_cost.back(), q});
  }
  report.message = std::to_string(o.iterations) + " evaluations (" + std::to_string(steps) + " steps)";
  report.tally(Termination::kIterationLimit, B);
  return report;
}

}  // namespace dexwrench
