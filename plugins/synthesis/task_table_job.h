// job.task_table: an experiment over tasks x methods (the paper's Tables III and IV).
// Each cell is one synthesis pipeline file (the task) with the method's overrides
// (`--set` assignments), run with its evaluator; the table of success rates, times and
// memory is printed beside the paper's figures and written as NAME.md and NAME.json
// ({"rows": [{"task", "method", "ss", ...}]}, what `dexwrench view` charts).
// A table that was stopped goes on from its finished cells (`resume`).
#pragma once

#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/job.h"

namespace dexwrench {

class TaskTableJob final : public Job {
 public:
  static std::vector<ConfigKey> keys();
  TaskTableJob(const Registry& registry, const Config& config);
  int run(const JobContext& context) override;

 private:
  struct Named {
    std::string name, path;
    std::vector<std::string> set;
  };
  std::string name_, title_, output_, paper_;
  bool resume_ = true;
  std::vector<Named> tasks_, methods_;
  std::vector<std::string> set_;
};

}  // namespace dexwrench
