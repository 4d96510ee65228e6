// Jobs: what `dexwrench run PIPELINE.json` runs. A pipeline file's top-level
// "type" names a job plugin ("job.gws_table", ...); the job's keys are the
// pipeline's schema and it builds the plugins the pipeline names through the
// registry it is handed.
#pragma once

#include <string>

namespace dexwrench {

class Registry;

struct JobContext {
  const Registry& registry;
  std::string pipeline_path;  // for messages
  std::string base_dir;       // folder of the pipeline file: relative paths resolve here
  bool quiet = false;         // no progress output
};

class Job {
 public:
  static constexpr const char* kKind = "job";
  virtual ~Job() = default;
  // Runs to completion; returns the process exit code. Throws Error on bad input.
  virtual int run(const JobContext& context) = 0;
};

}  // namespace dexwrench
