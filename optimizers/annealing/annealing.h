// optimizer.annealing: DexGraspNet's optimizer (Annealing in grasp_generation/utils/optimizer.py).
// Each step: an RMSProp-like gradient step on every pose (one running mean of the squared
// gradient shared by the batch), the problem's random state proposed anew (DexGraspNet's
// contact indices), then per pose a Metropolis test at a decaying temperature that keeps the
// new pose and state or restores the old ones.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/optimizer.h"

namespace dexwrench {

struct AnnealingOptions {
  std::int64_t iterations = 6000;    // n_iter
  double step_size = 0.005;          // step_size
  std::int64_t step_period = 50;     // stepsize_period
  double temperature = 18;           // starting_temperature
  double decay = 0.95;               // temperature_decay (also the step size's)
  std::int64_t annealing_period = 30;  // annealing_period
  double mu = 0.98;                  // mu: the new squared gradient's weight in the running mean
  double epsilon = 1e-6;             // added to the root of the running mean
  std::uint64_t seed = 0;            // Metropolis draws and proposals
};

// a * b^floor(t / period), as DexGraspNet's schedules (torch.div(..., rounding_mode='floor')).
inline double annealing_schedule(double a, double b, std::int64_t t, std::int64_t period) {
  return a * std::pow(b, static_cast<double>(t / period));
}

// The CUDA twin (annealing_cuda.cu); builds without CUDA throw Error.
OptimizerReport minimize_annealing_cuda(const AnnealingOptions& options, DeviceBatchProblem& problem, float* q,
                                        const ProgressCallback& on_progress);

class Annealing final : public Optimizer {
 public:
  explicit Annealing(const Config& config);
  explicit Annealing(AnnealingOptions options) : options_(options) {}
  static std::vector<ConfigKey> keys();
  OptimizerReport minimize(BatchProblem& problem, double* q, const ProgressCallback& on_progress) const override;
  // The same steps with q, costs and gradients on the device (annealing_cuda.cu).
  bool has_cuda() const override;
  OptimizerReport minimize_cuda(DeviceBatchProblem& problem, float* q,
                                const ProgressCallback& on_progress) const override;

 private:
  AnnealingOptions options_;
};

}  // namespace dexwrench
