// optimizer.@NAME@ (see README.md).
#pragma once

#include <cstdint>

#include "dexwrench/optimizer.h"

class @CLASS@ final : public dexwrench::Optimizer {
 public:
  @CLASS@(std::int64_t iterations, double step) : iterations_(iterations), step_(step) {}
  dexwrench::OptimizerReport minimize(dexwrench::BatchProblem& problem, double* q,
                                      const dexwrench::ProgressCallback& on_progress) const override;

 private:
  std::int64_t iterations_;  // the `iterations` key
  double step_;              // the `step` key
};
