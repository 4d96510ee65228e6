#include "greedy_gd.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dexwrench/error.h"
#include "dexwrench/optimizer_steps.h"

namespace dexwrench {
namespace {

constexpr std::int64_t kMaxCount = 10'000'000;

// Calls evaluate and counts the poses it covered.
void evaluate_counted(BatchProblem& problem, const double* q, double* cost, double* grad,
                      const std::vector<unsigned char>& active, OptimizerReport& report) {
  const std::int64_t n = std::count(active.begin(), active.end(), 1);
  if (n == 0) return;
  problem.evaluate(q, cost, grad, active.data());
  report.evaluations += n;
  report.calls += 1;
}

// Base step of each tangent coordinate [T], from its group's kind.
std::vector<double> base_steps(const std::vector<TangentGroup>& groups, const GreedyGdOptions& o) {
  return steps_by_kind(groups, {o.step_translation, o.step_rotation, o.step_joints, o.step_other});
}

// direction [T] = grad [T], scaled to unit length in each group when `normalize`.
// A group whose gradient is exactly zero gets a zero direction.
void direction_of(const double* grad, const std::vector<TangentGroup>& groups, bool normalize,
                  double* direction) {
  int start = 0;
  for (const TangentGroup& group : groups) {
    double norm2 = 0;
    for (int k = start; k < start + group.size; ++k) norm2 += grad[k] * grad[k];
    const double scale = !normalize ? 1.0 : (norm2 > 0 ? 1.0 / std::sqrt(norm2) : 0.0);
    for (int k = start; k < start + group.size; ++k) direction[k] = scale * grad[k];
    start += group.size;
  }
}

}  // namespace

std::vector<ConfigKey> GreedyGd::keys() {
  const GreedyGdOptions d;
  ConfigKey multipliers = numbers_key(
      "multipliers", d.multipliers, -1,
      "step multipliers tried in parallel each iteration; candidate j steps base · multipliers[j]");
  multipliers.min = 1e-6;
  multipliers.max = 100;
  return {
      int_key("iterations", d.iterations, 0, kMaxCount, "number of iterations"),
      number_key("step_translation", d.step_translation, 0, 10,
                 "base step of translation coordinates, metres (with normalize: the length "
                 "of the translation step)"),
      number_key("step_rotation", d.step_rotation, 0, 10,
                 "base step of rotation coordinates, radians"),
      number_key("step_joints", d.step_joints, 0, 10, "base step of joint coordinates, radians"),
      number_key("step_other", d.step_other, 0, 1e6,
                 "base step of coordinates of other kinds (problems that are not hand poses)"),
      multipliers,
      bool_key("normalize", d.normalize,
               "direction = gradient scaled to unit length per tangent group (translation, "
               "rotation, each finger); false: the raw gradient, the step is a learning rate"),
      number_key("decay", d.decay, 0.01, 1, "base step factor applied every decay_every iterations"),
      int_key("decay_every", d.decay_every, 0, kMaxCount,
              "iterations between step decays (0: never decay)"),
      bool_key("monotone", d.monotone,
               "keep a pose where it is when no candidate lowers its cost (the cost never "
               "rises); false: always move to the best candidate"),
      int_key("patience", d.patience, 0, kMaxCount,
              "stop when no pose improved for this many iterations (0: run all iterations; the "
              "CUDA backend stops at the same iteration)"),
      bool_key("cuda_graph", d.cuda_graph,
               "CUDA backend: capture one iteration in a CUDA graph and replay it (false: launch "
               "every kernel each iteration)"),
  };
}

GreedyGd::GreedyGd(const Config& config) {
  options_.iterations = config.integer("iterations");
  options_.step_translation = config.number("step_translation");
  options_.step_rotation = config.number("step_rotation");
  options_.step_joints = config.number("step_joints");
  options_.step_other = config.number("step_other");
  options_.multipliers = config.numbers("multipliers");
  options_.normalize = config.boolean("normalize");
  options_.decay = config.number("decay");
  options_.decay_every = config.integer("decay_every");
  options_.monotone = config.boolean("monotone");
  options_.patience = config.integer("patience");
  options_.cuda_graph = config.boolean("cuda_graph");
}

#ifdef DEXWRENCH_WITH_CUDA
bool GreedyGd::has_cuda() const { return true; }
#else
bool GreedyGd::has_cuda() const { return false; }
OptimizerReport minimize_greedy_cuda(const GreedyGdOptions&, const std::vector<double>&,
                                     const std::vector<TangentGroup>&, DeviceBatchProblem&, float*,
                                     const ProgressCallback&) {
  throw Error("optimizer.greedy_gd: this dexwrench was built without CUDA");
}
#endif

OptimizerReport GreedyGd::minimize_cuda(DeviceBatchProblem& problem, float* q,
                                        const ProgressCallback& on_progress) const {
  require(!options_.multipliers.empty(), "optimizer.greedy_gd: no step multipliers");
  std::vector<TangentGroup> groups = problem.tangent_groups();
  int total = 0;
  for (const TangentGroup& group : groups) total += group.size;
  require(total == problem.tangent_dim(), "optimizer.greedy_gd: tangent groups do not tile the tangent space");
  return minimize_greedy_cuda(options_, base_steps(groups, options_), groups, problem, q, on_progress);
}

OptimizerReport GreedyGd::minimize(BatchProblem& problem, double* q,
                                   const ProgressCallback& on_progress) const {
  const GreedyGdOptions& o = options_;
  const std::vector<TangentGroup> groups = checked_tangent_groups(problem);
  const std::int64_t B = problem.batch();
  const int D = problem.ambient_dim(), T = problem.tangent_dim();
  const int S = static_cast<int>(o.multipliers.size());
  require(S > 0, "optimizer.greedy_gd: no step multipliers");
  const std::vector<double> base = base_steps(groups, o);

  // Buffers, as a GPU version would allocate them once: candidates are [S][B][D].
  std::vector<double> cost(B), grad(B * T), direction(B * T), delta(B * T);
  std::vector<double> candidate_q(S * B * D), candidate_cost(S * B);
  // moved: the pose changed, so its gradient is stale. searching: its candidates may
  // differ from the last ones tried (a pose whose candidates all failed would fail
  // again with the same q and step, so it waits for the next decay).
  std::vector<unsigned char> all(B, 1), moved(B, 0), searching(B, 1);

  OptimizerReport report;
  evaluate_counted(problem, q, cost.data(), grad.data(), all, report);
  report.mean_cost.push_back(mean_of(cost));
  Termination why = Termination::kIterationLimit;
  report.message = std::to_string(o.iterations) + " iterations";

  double scale = 1.0;
  std::int64_t idle = 0;  // iterations in a row without any pose improving
  for (std::int64_t it = 1; it <= o.iterations; ++it) {
    // Step decay every decay_every iterations (BODex: x0.95 every 50); every pose may
    // find a step again.
    if (o.decay_every > 0 && it > 1 && (it - 1) % o.decay_every == 0 && o.decay != 1.0) {
      scale *= o.decay;
      std::fill(searching.begin(), searching.end(), 1);
    }

    // One batched gradient evaluation, at the poses that moved (the others keep theirs).
    evaluate_counted(problem, q, cost.data(), grad.data(), moved, report);

    // Direction per pose: the gradient, normalized per group.
    for (std::int64_t b = 0; b < B; ++b)
      direction_of(&grad[b * T], groups, o.normalize, &direction[b * T]);

    // Candidates: every multiplier at once, each one batched cost evaluation.
    for (int s = 0; s < S; ++s) {
      const double factor = -scale * o.multipliers[s];
      for (std::int64_t b = 0; b < B; ++b)
        for (int k = 0; k < T; ++k) delta[b * T + k] = factor * base[k] * direction[b * T + k];
      problem.retract(q, delta.data(), &candidate_q[s * B * D], B);
      evaluate_counted(problem, &candidate_q[s * B * D], &candidate_cost[s * B], nullptr,
                       searching, report);
    }

    // Per pose keep the best candidate if it lowers the cost (NaN never wins).
    bool improved = false;
    for (std::int64_t b = 0; b < B; ++b) {
      moved[b] = 0;
      if (!searching[b]) continue;
      const double current = cost[b];
      double best_cost = o.monotone && !std::isnan(current)
                             ? current
                             : std::numeric_limits<double>::infinity();
      int best = -1;
      for (int s = 0; s < S; ++s) {
        if (candidate_cost[s * B + b] < best_cost) {
          best_cost = candidate_cost[s * B + b];
          best = s;
        }
      }
      if (best < 0) {
        searching[b] = 0;
        continue;
      }
      std::copy_n(&candidate_q[(best * B + b) * D], D, &q[b * D]);
      improved = improved || best_cost < current || std::isnan(current);
      cost[b] = best_cost;
      moved[b] = 1;
    }

    // Bookkeeping: mean cost, progress, early stop.
    report.iterations = it;
    report.mean_cost.push_back(mean_of(cost));
    if (on_progress) on_progress({it, o.iterations, report.mean_cost.back(), q});
    idle = improved ? 0 : idle + 1;
    if (o.patience > 0 && idle >= o.patience) {
      why = Termination::kNoProgress;
      report.message = "no pose improved for " + std::to_string(o.patience) +
                           " iterations (stopped after " + std::to_string(it) + ")";
      break;
    }
  }
  report.tally(why, B);  // the batch stops together
  return report;
}

}  // namespace dexwrench
