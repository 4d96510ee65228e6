// The only file that includes Ceres headers.
#include "ceres_optimizer.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/manifold.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <utility>

#include "dexwrench/error.h"

namespace dexwrench {
namespace {

constexpr std::int64_t kMaxCount = 10'000'000;

// What Ceres needs to know about one pose and the state shared by all of them.
struct PoseContext {
  PoseContext(BatchProblem& p, SinglePoseEvaluator& e) : problem(p), evaluator(e) {}
  BatchProblem& problem;
  SinglePoseEvaluator& evaluator;
  std::int64_t pose = 0;
  std::exception_ptr failure;  // an exception from evaluate, rethrown after Solve
};

// The pose's cost. Ceres asks for an "ambient" gradient [D] and multiplies it by the
// Plus Jacobian [D][T]; PoseManifold's Jacobian is [I_T; 0], so the tangent gradient
// goes in the first T entries and the product gives it back exactly (see README).
class PoseFunction final : public ceres::FirstOrderFunction {
 public:
  explicit PoseFunction(PoseContext& context) : c_(context) {}
  int NumParameters() const override { return c_.problem.ambient_dim(); }

  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    if (c_.failure) return false;
    try {
      *cost = c_.evaluator.evaluate(c_.pose, x, gradient);
    } catch (...) {
      c_.failure = std::current_exception();
      return false;
    }
    if (!std::isfinite(*cost)) return false;
    if (gradient) {
      const int D = c_.problem.ambient_dim(), T = c_.problem.tangent_dim();
      std::fill(gradient + T, gradient + D, 0.0);
      for (int k = 0; k < T; ++k)
        if (!std::isfinite(gradient[k])) return false;
    }
    return true;
  }

 private:
  PoseContext& c_;
};

// The pose manifold: Plus is the problem's retract of one pose. Its Plus Jacobian is
// [I_T; 0] in the coordinates PoseFunction writes its gradient in; GradientProblemSolver
// uses Plus and RightMultiplyByPlusJacobian only, never Minus.
class PoseManifold final : public ceres::Manifold {
 public:
  explicit PoseManifold(const BatchProblem& problem) : problem_(problem) {}
  int AmbientSize() const override { return problem_.ambient_dim(); }
  int TangentSize() const override { return problem_.tangent_dim(); }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    problem_.retract(x, delta, x_plus_delta, 1);
    return true;
  }
  bool PlusJacobian(const double*, double* jacobian) const override {
    const int D = AmbientSize(), T = TangentSize();
    std::fill(jacobian, jacobian + D * T, 0.0);
    for (int k = 0; k < T; ++k) jacobian[k * T + k] = 1.0;
    return true;
  }
  // tangent [rows][T] = ambient [rows][D] · [I_T; 0]: the first T columns.
  bool RightMultiplyByPlusJacobian(const double*, const int rows, const double* ambient,
                                   double* tangent) const override {
    const int D = AmbientSize(), T = TangentSize();
    for (int r = 0; r < rows; ++r) std::copy_n(ambient + r * D, T, tangent + r * T);
    return true;
  }
  bool Minus(const double*, const double*, double*) const override { return false; }
  bool MinusJacobian(const double*, double*) const override { return false; }

 private:
  const BatchProblem& problem_;
};

ceres::GradientProblemSolver::Options solver_options(const CeresOptions& o) {
  ceres::GradientProblemSolver::Options options;
  options.max_num_iterations = static_cast<int>(o.iterations);
  options.max_lbfgs_rank = static_cast<int>(o.lbfgs_rank);
  if (o.direction == "lbfgs") options.line_search_direction_type = ceres::LBFGS;
  if (o.direction == "bfgs") options.line_search_direction_type = ceres::BFGS;
  if (o.direction == "nonlinear_conjugate_gradient")
    options.line_search_direction_type = ceres::NONLINEAR_CONJUGATE_GRADIENT;
  if (o.direction == "steepest_descent") options.line_search_direction_type = ceres::STEEPEST_DESCENT;
  options.line_search_type = o.line_search == "armijo" ? ceres::ARMIJO : ceres::WOLFE;
  options.function_tolerance = o.function_tolerance;
  options.gradient_tolerance = o.gradient_tolerance;
  options.parameter_tolerance = o.parameter_tolerance;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

Termination termination_of(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS: return Termination::kConverged;
    case ceres::NO_CONVERGENCE: return Termination::kIterationLimit;
    default: return Termination::kFailure;
  }
}

// "CONVERGENCE: 98, NO_CONVERGENCE: 2; 7 restarts (last message: ...)".
std::string termination_text(const std::map<std::string, std::int64_t>& counts,
                             std::int64_t restarts, const std::string& message) {
  std::string text;
  for (const auto& [type, count] : counts)
    text += (text.empty() ? "" : ", ") + type + ": " + std::to_string(count);
  text += "; " + std::to_string(restarts) + " restarts";
  return message.empty() ? text : text + " (last message: " + message + ")";
}

}  // namespace

std::vector<ConfigKey> CeresOptimizer::keys() {
  const CeresOptions d;
  return {
      int_key("iterations", d.iterations, 0, kMaxCount, "most iterations per pose"),
      string_key("direction", d.direction,
                 {"lbfgs", "bfgs", "nonlinear_conjugate_gradient", "steepest_descent"},
                 "line search direction"),
      int_key("lbfgs_rank", d.lbfgs_rank, 1, 1000, "L-BFGS memory (pairs of past steps)"),
      string_key("line_search", d.line_search, {"wolfe", "armijo"},
                 "line search; lbfgs and bfgs need wolfe"),
      number_key("function_tolerance", d.function_tolerance, 0, 1,
                 "stop when the relative cost change is below this"),
      number_key("gradient_tolerance", d.gradient_tolerance, 0, 1,
                 "stop when max |q - q ⊕ (-grad)| is below this"),
      number_key("parameter_tolerance", d.parameter_tolerance, 0, 1,
                 "stop when the relative step is below this"),
      int_key("max_restarts", d.max_restarts, 0, 1000,
              "restarts with a fresh L-BFGS memory while a solve still lowers the cost (steps "
              "clamped at joint limits make the memory inconsistent)"),
  };
}

CeresOptimizer::CeresOptimizer(const Config& config)
    : CeresOptimizer(
          CeresOptions{config.integer("iterations"), config.string("direction"),
                       config.integer("lbfgs_rank"), config.string("line_search"),
                       config.number("function_tolerance"), config.number("gradient_tolerance"),
                       config.number("parameter_tolerance"), config.integer("max_restarts")},
          config.where()) {}

CeresOptimizer::CeresOptimizer(CeresOptions options, const std::string& where)
    : options_(std::move(options)) {
  // Ceres' own rule, said in this plugin's keys.
  const bool quasi_newton = options_.direction == "lbfgs" || options_.direction == "bfgs";
  require(!(quasi_newton && options_.line_search == "armijo"),
          child_path(where, "line_search") + ": \"armijo\" cannot be used with direction \"" +
              options_.direction +
              "\" (Ceres needs \"wolfe\" for lbfgs and bfgs; armijo suits steepest_descent and "
              "nonlinear_conjugate_gradient)");
  std::string error;
  require(solver_options(options_).IsValid(&error), where + ": Ceres refuses the options: " + error);
}

OptimizerReport CeresOptimizer::minimize(BatchProblem& problem, double* q,
                                         const ProgressCallback& on_progress) const {
  checked_tangent_groups(problem);
  const std::int64_t B = problem.batch();
  const int D = problem.ambient_dim(), T = problem.tangent_dim();
  require(D >= T, "optimizer.ceres: ambient dim " + std::to_string(D) +
                      " is smaller than the tangent dim " + std::to_string(T));
  ceres::GradientProblemSolver::Options options = solver_options(options_);

  // Every pose's cost at the start: the batch mean as it stands, for progress.
  OptimizerReport report;
  std::vector<double> cost = start_costs(problem, q, report);

  // One pose after another: evaluate need not be thread-safe, and Ceres owns its loop.
  SinglePoseEvaluator evaluator(problem, q, report);
  PoseContext context(problem, evaluator);
  std::vector<std::vector<double>> history(B);  // cost per Ceres iteration, per pose
  std::map<std::string, std::int64_t> terminations;
  std::string last_type, last_message;
  ceres::TerminationType last_termination = ceres::NO_CONVERGENCE;
  std::int64_t restarts = 0;  // restarts that lowered the cost further
  for (std::int64_t b = 0; b < B; ++b) {
    context.pose = b;
    history[b].push_back(cost[b]);
    // Solve; while a solve still lowered the cost, restart it with a fresh L-BFGS memory
    // (a step the retract clamped at a bound leaves the memory inconsistent, and the
    // line search then stalls) until the iterations are spent.
    for (std::int64_t restart = 0;; ++restart) {
      const std::int64_t done = static_cast<std::int64_t>(history[b].size()) - 1;
      options.max_num_iterations = static_cast<int>(options_.iterations - done);
      // The problem owns neither: GradientProblem deletes both.
      ceres::GradientProblem pose_problem(new PoseFunction(context), new PoseManifold(problem));
      ceres::GradientProblemSolver::Summary summary;
      ceres::Solve(options, pose_problem, &q[b * D], &summary);
      if (context.failure) std::rethrow_exception(context.failure);

      // Bookkeeping: cost per iteration (iteration 0 is the solve's start), why it stopped.
      for (std::size_t it = 1; it < summary.iterations.size(); ++it)
        history[b].push_back(summary.iterations[it].cost);
      const double before = cost[b];
      cost[b] = history[b].back();
      last_type = ceres::TerminationTypeToString(summary.termination_type);
      last_termination = summary.termination_type;
      if (summary.termination_type != ceres::CONVERGENCE) last_message = summary.message;

      // Restart only while solves still pay off.
      const bool improved = before - cost[b] > options_.function_tolerance * std::abs(before);
      if (restart > 0 && improved) restarts += 1;
      const bool spent = static_cast<std::int64_t>(history[b].size()) - 1 >= options_.iterations;
      if (!improved || spent || restart >= options_.max_restarts) break;
    }
    terminations[last_type] += 1;
    report.tally(termination_of(last_termination));
    if (on_progress) on_progress({b + 1, B, mean_of(cost)});
  }

  record_histories(history, report);
  report.message = termination_text(terminations, restarts, last_message);
  return report;
}

}  // namespace dexwrench
