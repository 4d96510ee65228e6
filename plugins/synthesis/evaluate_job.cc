#include "evaluate_job.h"

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "dexwrench/pipeline.h"

namespace dexwrench {

std::vector<ConfigKey> EvaluateJob::keys() {
  return {required(string_key("run", "", {}, "run folder written by job.synthesis")),
          json_key("evaluator", "evaluator block (default: the run's own, else {\"type\": \"evaluator.mujoco\"})"),
          int_key("mjcf_pose", 0, 0, 1LL << 40, "with mjcf_out: the pose whose scene is written"),
          string_key("mjcf_out", "", {}, "write the scene of one pose here instead of evaluating")};
}

EvaluateJob::EvaluateJob(const Registry& registry, const Config& config)
    : run_dir_(config.string("run")), mjcf_out_(config.string("mjcf_out")), mjcf_pose_(config.integer("mjcf_pose")) {
  const std::string summary_path = run_dir_ + "/summary.json";
  require(std::filesystem::exists(summary_path) || !std::filesystem::exists(run_dir_ + "/objects.json"),
          config.where("run") + ": " + run_dir_ + " holds the run folders of several objects (objects.json); "
                                               "name one of them");
  require(std::filesystem::exists(summary_path),
          config.where("run") + ": " + summary_path + " does not exist (expected a run folder of job.synthesis)");
  const nlohmann::json summary = read_json_file(summary_path);
  require(summary.contains("settings") && summary["settings"].is_object(),
          summary_path + ": no \"settings\" (written by an older dexwrench?); rerun the synthesis");
  nlohmann::json settings = summary["settings"];
  if (!config.json("evaluator").is_null()) settings["evaluator"] = config.json("evaluator");
  if (!settings.contains("evaluator") || settings["evaluator"].is_null())
    settings["evaluator"] = {{"type", "evaluator.mujoco"}};
  settings["name"] = summary.value("name", std::string("run"));
  const std::string where = summary_path + ": settings";
  job_ = std::make_unique<SynthesisJob>(registry, Config::parse(settings, synthesis_keys(), where, {}));
}

int EvaluateJob::run(const JobContext& context) {
  if (!mjcf_out_.empty()) {
    write_file_atomic(mjcf_out_, job_->export_scene(run_dir_, mjcf_pose_));
    std::printf("wrote the scene of pose %lld of %s to %s\n", static_cast<long long>(mjcf_pose_), run_dir_.c_str(),
                mjcf_out_.c_str());
    return 0;
  }
  job_->evaluate_run(run_dir_, context.quiet);
  std::printf("  run folder: %s\n", run_dir_.c_str());
  return 0;
}

}  // namespace dexwrench
