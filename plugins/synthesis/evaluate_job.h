// job.evaluate: what `dexwrench eval RUN_DIR` and `dexwrench mjcf RUN_DIR` run. Rebuilds
// the synthesis job from the run's summary.json ("settings"), with the evaluator block
// given here (or the run's own, or evaluator.mujoco's defaults), then simulates the
// run's poses or writes one pose's scene.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/job.h"
#include "synthesis_job.h"

namespace dexwrench {

class EvaluateJob final : public Job {
 public:
  static std::vector<ConfigKey> keys();
  EvaluateJob(const Registry& registry, const Config& config);
  int run(const JobContext& context) override;

 private:
  std::string run_dir_, mjcf_out_;
  std::int64_t mjcf_pose_;
  std::unique_ptr<SynthesisJob> job_;
};

}  // namespace dexwrench
