#include "dexwrench/optimizer.h"

#include <cstdio>

namespace dexwrench {

const char* termination_name(Termination termination) {
  switch (termination) {
    case Termination::kConverged: return "converged";
    case Termination::kIterationLimit: return "iteration_limit";
    case Termination::kNoProgress: return "no_progress";
    case Termination::kFailure: return "failure";
  }
  return "?";
}

void OptimizerReport::tally(Termination why, std::int64_t poses) {
  poses_by_termination[static_cast<int>(why)] += poses;
  int most = 0;
  for (int t = 1; t < kTerminationCount; ++t)
    if (poses_by_termination[t] > poses_by_termination[most]) most = t;
  termination = static_cast<Termination>(most);
}

std::string OptimizerReport::brief_report() const {
  std::int64_t poses = 0;
  for (const std::int64_t n : poses_by_termination) poses += n;
  const std::int64_t agreeing = poses_by_termination[static_cast<int>(termination)];
  char line[256];
  std::snprintf(line, sizeof line, "%s (%lld of %lld poses), %lld iterations, %lld evaluations, cost %.6g -> %.6g, %.3g s",
                termination_name(termination), static_cast<long long>(agreeing), static_cast<long long>(poses),
                static_cast<long long>(iterations), static_cast<long long>(evaluations), initial_cost(), final_cost(),
                seconds);
  return line;
}

std::vector<double> start_costs(BatchProblem& problem, const double* q, OptimizerReport& report) {
  const std::int64_t B = problem.batch();
  std::vector<double> cost(B);
  if (B == 0) return cost;
  const std::vector<unsigned char> all(B, 1);
  problem.evaluate(q, cost.data(), nullptr, all.data());
  report.evaluations += B;
  report.calls += 1;
  return cost;
}

void record_histories(const std::vector<std::vector<double>>& history, OptimizerReport& report) {
  std::size_t longest = 1;
  for (const auto& h : history) longest = std::max(longest, h.size());
  report.iterations = static_cast<std::int64_t>(longest) - 1;
  report.mean_cost.clear();
  std::vector<double> at(history.size());
  for (std::size_t it = 0; it < longest; ++it) {
    for (std::size_t b = 0; b < history.size(); ++b) at[b] = history[b][std::min(it, history[b].size() - 1)];
    report.mean_cost.push_back(mean_of(at));
  }
}

}  // namespace dexwrench
