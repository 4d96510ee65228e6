#include "nlopt_optimizer.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <utility>

#include "dexwrench/error.h"

namespace dexwrench {
namespace {

constexpr std::int64_t kMaxCount = 10'000'000;

const std::map<std::string, nlopt_algorithm>& algorithms() {
  static const std::map<std::string, nlopt_algorithm> table = {
      {"LD_LBFGS", NLOPT_LD_LBFGS},     {"LD_MMA", NLOPT_LD_MMA},
      {"LD_SLSQP", NLOPT_LD_SLSQP},     {"LN_BOBYQA", NLOPT_LN_BOBYQA},
      {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD}, {"LN_COBYLA", NLOPT_LN_COBYLA}};
  return table;
}

std::vector<std::string> algorithm_names() {
  std::vector<std::string> names;
  for (const auto& [name, algorithm] : algorithms()) names.push_back(name);
  return names;
}

// One pose's run: the chart, the best pose so far and its cost after every evaluation.
struct PoseRun {
  PoseRun(BatchProblem& p, SinglePoseEvaluator& e) : problem(p), evaluator(e) {}
  BatchProblem& problem;
  SinglePoseEvaluator& evaluator;
  std::int64_t pose = 0;
  bool uses_gradient = false;
  double chart_radius = 0;
  std::vector<std::pair<int, int>> rotations;  // (start, size) of each rotation group

  std::vector<double> base, q;   // q0 and q0 ⊕ x [D]
  std::vector<double> best_q;    // [D]
  double best_cost = 0;
  std::vector<double> history;   // best cost after each evaluation
  nlopt_opt opt = nullptr;       // the current round's optimizer, to stop it
  bool recentre = false;
  std::exception_ptr failure;    // an exception from evaluate, rethrown after the round
};

// Largest rotation in the offset x: how far the chart is from its centre.
double rotation_offset(const PoseRun& run, const double* x) {
  double largest = 0;
  for (const auto& [start, size] : run.rotations) {
    double norm2 = 0;
    for (int k = start; k < start + size; ++k) norm2 += x[k] * x[k];
    largest = std::max(largest, std::sqrt(norm2));
  }
  return largest;
}

// f(x) = cost(q0 ⊕ x). Its gradient is approximated by the tangent gradient at
// q0 ⊕ x (exact at x = 0 and for Euclidean coordinates; see README).
double objective(unsigned n, const double* x, double* grad, void* data) {
  PoseRun& run = *static_cast<PoseRun*>(data);
  double cost = HUGE_VAL;
  try {
    run.problem.retract(run.base.data(), x, run.q.data(), 1);
    cost = run.evaluator.evaluate(run.pose, run.q.data(), grad);
  } catch (...) {
    run.failure = std::current_exception();
    nlopt_force_stop(run.opt);
    return HUGE_VAL;
  }
  // A pose that cannot be evaluated here: the worst cost, no direction.
  if (!std::isfinite(cost)) {
    if (grad) std::fill(grad, grad + n, 0.0);
    cost = HUGE_VAL;
  }
  // Keep the best pose; re-centre once a gradient run has gone too far from the centre.
  if (cost < run.best_cost) {
    run.best_cost = cost;
    run.best_q = run.q;
    if (run.uses_gradient && rotation_offset(run, x) > run.chart_radius) {
      run.recentre = true;
      nlopt_force_stop(run.opt);
    }
  }
  run.history.push_back(run.best_cost);
  return cost;
}

Termination termination_of(nlopt_result result) {
  if (result == NLOPT_MAXEVAL_REACHED || result == NLOPT_MAXTIME_REACHED) return Termination::kIterationLimit;
  return result > 0 ? Termination::kConverged : Termination::kFailure;  // SUCCESS, *TOL_REACHED, STOPVAL
}

// "FTOL_REACHED: 5, MAXEVAL_REACHED: 3; 12 re-centrings".
std::string termination_text(const std::map<std::string, std::int64_t>& counts,
                             std::int64_t recentres) {
  std::string text;
  for (const auto& [result, count] : counts)
    text += (text.empty() ? "" : ", ") + result + ": " + std::to_string(count);
  return text + "; " + std::to_string(recentres) + " re-centrings";
}

}  // namespace

std::vector<ConfigKey> NloptOptimizer::keys() {
  const NloptOptions d;
  return {
      string_key("algorithm", d.algorithm, algorithm_names(),
                 "NLopt algorithm: LD_ use the gradient, LN_ only costs"),
      int_key("max_evaluations", d.max_evaluations, 1, kMaxCount,
              "most cost evaluations per pose, over all re-centrings"),
      number_key("ftol_rel", d.ftol_rel, 0, 1, "stop when the relative cost change is below this"),
      number_key("xtol_abs", d.xtol_abs, 0, 1,
                 "stop when every tangent coordinate moves less than this (metres, radians)"),
      number_key("step_translation", d.step_translation, 1e-9, 10,
                 "initial step of translation coordinates, metres (LN_ methods, LD_MMA)"),
      number_key("step_rotation", d.step_rotation, 1e-9, 10, "initial step of rotation, radians"),
      number_key("step_joints", d.step_joints, 1e-9, 10, "initial step of joints, radians"),
      number_key("step_other", d.step_other, 1e-9, 1e6, "initial step of other coordinates"),
      number_key("chart_radius", d.chart_radius, 0.01, 3,
                 "LD_ methods: re-centre the chart once the rotation offset exceeds this, radians"),
      int_key("vector_storage", d.vector_storage, 0, 1000, "L-BFGS memory (0: NLopt's choice)"),
  };
}

NloptOptimizer::NloptOptimizer(const Config& config) {
  options_.algorithm = config.string("algorithm");
  options_.max_evaluations = config.integer("max_evaluations");
  options_.ftol_rel = config.number("ftol_rel");
  options_.xtol_abs = config.number("xtol_abs");
  options_.step_translation = config.number("step_translation");
  options_.step_rotation = config.number("step_rotation");
  options_.step_joints = config.number("step_joints");
  options_.step_other = config.number("step_other");
  options_.chart_radius = config.number("chart_radius");
  options_.vector_storage = config.integer("vector_storage");
}

OptimizerReport NloptOptimizer::minimize(BatchProblem& problem, double* q,
                                         const ProgressCallback& on_progress) const {
  const NloptOptions& o = options_;
  const auto found = algorithms().find(o.algorithm);
  require(found != algorithms().end(), "optimizer.nlopt: unknown algorithm '" + o.algorithm + "'");
  const std::vector<TangentGroup> groups = checked_tangent_groups(problem);
  const std::int64_t B = problem.batch();
  const int D = problem.ambient_dim(), T = problem.tangent_dim();

  // Initial steps per coordinate and where the rotations are.
  std::vector<double> steps;
  std::vector<std::pair<int, int>> rotations;
  for (const TangentGroup& group : groups) {
    double step = o.step_other;
    if (group.kind == TangentKind::kTranslation) step = o.step_translation;
    if (group.kind == TangentKind::kRotation) {
      step = o.step_rotation;
      rotations.emplace_back(static_cast<int>(steps.size()), group.size);
    }
    if (group.kind == TangentKind::kJoints) step = o.step_joints;
    steps.insert(steps.end(), group.size, step);
  }

  // Every pose's cost at the start: the batch mean as it stands, for progress.
  OptimizerReport report;
  std::vector<double> cost = start_costs(problem, q, report);

  // One pose after another: evaluate need not be thread-safe, and NLopt owns its loop.
  SinglePoseEvaluator evaluator(problem, q, report);
  std::vector<std::vector<double>> history(B);  // [start, best after each evaluation]
  std::map<std::string, std::int64_t> results;
  std::int64_t recentres = 0;
  for (std::int64_t b = 0; b < B; ++b) {
    PoseRun run(problem, evaluator);
    run.pose = b;
    run.uses_gradient = o.algorithm.rfind("LD_", 0) == 0;
    run.chart_radius = o.chart_radius;
    run.rotations = rotations;
    run.base.assign(q + b * D, q + (b + 1) * D);
    run.q = run.base;
    run.best_q = run.base;
    run.best_cost = std::isfinite(cost[b]) ? cost[b] : HUGE_VAL;

    // Rounds: optimize x around the base; re-centre on the best pose when asked to.
    nlopt_result result = NLOPT_MAXEVAL_REACHED;
    while (static_cast<std::int64_t>(run.history.size()) < o.max_evaluations) {
      std::unique_ptr<nlopt_opt_s, void (*)(nlopt_opt)> opt(nlopt_create(found->second, T),
                                                             nlopt_destroy);
      require(opt != nullptr, "optimizer.nlopt: cannot create " + o.algorithm);
      nlopt_set_min_objective(opt.get(), objective, &run);
      nlopt_set_maxeval(opt.get(),
                        static_cast<int>(o.max_evaluations - run.history.size()));
      nlopt_set_ftol_rel(opt.get(), o.ftol_rel);
      nlopt_set_xtol_abs1(opt.get(), o.xtol_abs);
      nlopt_set_initial_step(opt.get(), steps.data());
      if (o.vector_storage > 0)
        nlopt_set_vector_storage(opt.get(), static_cast<unsigned>(o.vector_storage));
      run.opt = opt.get();
      run.recentre = false;
      const double round_start = run.best_cost;
      std::vector<double> x(T, 0.0);
      double f = 0;
      result = nlopt_optimize(opt.get(), x.data(), &f);
      if (run.failure) std::rethrow_exception(run.failure);
      // A gradient run that failed after making progress (its line search may have met
      // the chart's approximate gradient) also starts again from the best pose.
      const bool failed_forward = run.uses_gradient && result < 0 && result != NLOPT_FORCED_STOP &&
                                  run.best_cost < round_start;
      if (!run.recentre && !failed_forward) break;
      run.base = run.best_q;
      recentres += 1;
    }

    // Bookkeeping: the best pose, its cost per evaluation, why it stopped.
    std::copy(run.best_q.begin(), run.best_q.end(), q + b * D);
    history[b].push_back(cost[b]);
    history[b].insert(history[b].end(), run.history.begin(), run.history.end());
    if (std::isfinite(run.best_cost)) cost[b] = run.best_cost;
    results[nlopt_result_to_string(result)] += 1;
    report.tally(termination_of(result));
    if (on_progress) on_progress({b + 1, B, mean_of(cost)});
  }

  record_histories(history, report);
  report.message = termination_text(results, recentres);
  return report;
}

}  // namespace dexwrench
