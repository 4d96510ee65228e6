// dexwrench: task-oriented dexterous hand pose synthesis.
//
//   dexwrench plugins [NAME]               list plugins and their config keys
//   dexwrench gws --contacts FILE ...      sample the grasp wrench space boundary
//   dexwrench run PIPELINE.json [--set k=v] run a pipeline (experiments, synthesis)
//   dexwrench view RUN_DIR|TABLE.json       an HTML page of a run or an experiment table
//   dexwrench eval RUN_DIR [--set k=v]     simulate a run's poses again (evaluator.mujoco)
//   dexwrench mjcf RUN_DIR --pose N --out F one pose's scene as MJCF, for MuJoCo's tools
//   dexwrench new energy|optimizer|contact NAME   a plugin project to start from
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "dexwrench/error.h"
#include "dexwrench/job.h"
#include "dexwrench/pipeline.h"
#include "dexwrench/plugin_loader.h"
#include "dexwrench/registry.h"
#include <nlohmann/json.hpp>

namespace {

int run_pipeline(const dexwrench::Registry& registry, const std::string& path,
                 const std::vector<std::string>& overrides, bool quiet) {
  const dexwrench::Pipeline pipeline = dexwrench::load_pipeline(path, overrides);
  try {
    auto job = registry.create<dexwrench::Job>(*pipeline.json, path + ":");
    return job->run({registry, pipeline.path, pipeline.base_dir, quiet});
  } catch (const dexwrench::Error& e) {
    throw dexwrench::Error(dexwrench::attribute_error(pipeline, e.what()));  // the file that wrote the key
  }
}

// `eval` and `mjcf` run job.evaluate on a run folder; --set edits its block
// ("evaluator.steps=100").
int run_evaluate(const dexwrench::Registry& registry, nlohmann::json block, const std::vector<std::string>& overrides,
                 bool quiet) {
  block["type"] = "job.evaluate";
  // Start from the run's own evaluator block so that --set can edit single keys.
  const std::string summary = block["run"].get<std::string>() + "/summary.json";
  nlohmann::json evaluator = {{"type", "evaluator.mujoco"}};
  if (std::filesystem::exists(summary)) {
    const nlohmann::json s = dexwrench::read_json_file(summary);
    if (s.contains("settings") && s["settings"].contains("evaluator") && s["settings"]["evaluator"].is_object())
      evaluator = s["settings"]["evaluator"];
  }
  block["evaluator"] = evaluator;
  dexwrench::apply_overrides(block, overrides);
  auto job = registry.create<dexwrench::Job>(block, "dexwrench eval:");
  return job->run({registry, block["run"].get<std::string>(), ".", quiet});
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dexwrench: task-oriented dexterous hand pose synthesis"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("dexwrench ") + DEXWRENCH_VERSION_STRING);

  std::string plugin_name;
  auto* plugins = app.add_subcommand("plugins", "List the loaded plugins and their config keys");
  plugins->add_option("name", plugin_name, "Show one plugin (e.g. contact.pcf)");

  dexwrench::cli::GwsOptions gws;
  auto* gws_cmd = app.add_subcommand("gws", "Sample the grasp wrench space boundary of contacts");
  gws_cmd->add_option("--contacts", gws.contacts,
                      "JSON {\"points\": [[x,y,z],...], \"normals\": [[nx,ny,nz],...]}")
      ->required();
  gws_cmd->add_option("--mu", gws.mu, "Friction coefficient (> 0)")->required();
  gws_cmd->add_option("--model", gws.model, "Contact model")->check(CLI::IsMember({"pcf", "sfc"}));
  gws_cmd->add_option("--mu2", gws.mu2, "Torsional friction of the soft contact (sfc)");
  gws_cmd->add_option("--samples", gws.samples, "Number of directions K")->default_val(100000);
  gws_cmd->add_option("--delta", gws.delta_deg, "Relaxation angle in degrees (0: exact)")
      ->default_val(15.0);
  gws_cmd->add_option("--seed", gws.seed, "Seed of the directions")->default_val(0);
  gws_cmd->add_flag("--no-normalize", gws.no_normalize, "Switch contact position normalization off");
  gws_cmd->add_option("--backend", gws.backend, "cpu or cuda")
      ->check(CLI::IsMember({"cpu", "cuda"}));
  gws_cmd->add_flag("--npy", gws.npy, "Also write OUT.directions.npy and OUT.points.npy ([K, 6])");
  gws_cmd->add_option("--out", gws.out, "Output JSON")->required();

  std::string pipeline_path;
  std::vector<std::string> overrides;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "Run a pipeline file");
  run->add_option("pipeline", pipeline_path, "Pipeline JSON")->required();
  run->add_option("--set", overrides, "Override a pipeline value: KEY.PATH=VALUE (repeatable)");
  run->add_flag("--quiet,-q", quiet, "No progress output");

  dexwrench::cli::ViewOptions view;
  auto* view_cmd = app.add_subcommand("view", "Write an HTML page of a run folder or of an experiment table");
  view_cmd->add_option("input", view.input, "Run folder (summary.json, .npy) or table JSON {\"rows\": [...]}")
      ->required();
  view_cmd->add_option("--out", view.out, "Output HTML (default RUN_DIR/view.html, TABLE.html)");
  view_cmd->add_option("--pose", view.pose, "Pose shown first (0-based)")->default_val(0);
  view_cmd->add_option("--gws-samples", view.gws_samples, "GWS directions per pose in the wrench views")
      ->default_val(2000);
  view_cmd->add_option("--seed", view.seed, "Seed of those directions")->default_val(0);
  view_cmd->add_flag("--table", view.table, "The input is an experiment table (implied by a file)");
  view_cmd->add_option("--metric", view.metric, "Row key of the table charted")->default_val("ss");

  std::string eval_dir, mjcf_out;
  std::vector<std::string> eval_overrides;
  std::int64_t mjcf_pose = 0;
  auto* eval_cmd = app.add_subcommand("eval", "Simulate the poses of a run folder (again) and add the results to it");
  eval_cmd->add_option("run", eval_dir, "Run folder written by a synthesis pipeline")->required();
  eval_cmd->add_option("--set", eval_overrides, "Override the evaluator: evaluator.KEY=VALUE (repeatable)");
  eval_cmd->add_flag("--quiet,-q", quiet, "No progress output");
  auto* mjcf_cmd = app.add_subcommand("mjcf", "Write one pose of a run folder as an MJCF scene (hand + object)");
  mjcf_cmd->add_option("run", eval_dir, "Run folder written by a synthesis pipeline")->required();
  mjcf_cmd->add_option("--pose", mjcf_pose, "Pose index (0-based)")->default_val(0);
  mjcf_cmd->add_option("--out", mjcf_out, "Output .xml")->required();
  mjcf_cmd->add_option("--set", eval_overrides, "Override the evaluator: evaluator.KEY=VALUE (repeatable)");

  dexwrench::cli::NewOptions new_options;
  auto* new_cmd = app.add_subcommand("new", "Write a plugin project to start from: plugin, register.cc, test, README, "
                                            "CMakeLists.txt and a pipeline (docs/writing_plugins.md)");
  new_cmd->add_option("kind", new_options.kind, "energy, optimizer or contact")
      ->required()
      ->check(CLI::IsMember({"energy", "optimizer", "contact"}));
  new_cmd->add_option("name", new_options.name, "The plugin's name: KIND.NAME, libdexwrench_NAME.so")->required();
  new_cmd->add_option("--out", new_options.out, "The new folder (default NAME)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*new_cmd) return dexwrench::cli::run_new(new_options);  // needs no plugins
    dexwrench::Registry registry;
    dexwrench::load_plugins(registry, dexwrench::default_plugin_dirs());
    if (*plugins) return dexwrench::cli::run_plugins(registry, plugin_name);
    if (*gws_cmd) return dexwrench::cli::run_gws(registry, gws);
    if (*run) return run_pipeline(registry, pipeline_path, overrides, quiet);
    if (*view_cmd) return dexwrench::cli::run_view(registry, view);
    if (*eval_cmd) return run_evaluate(registry, {{"run", eval_dir}}, eval_overrides, quiet);
    if (*mjcf_cmd)
      return run_evaluate(registry, {{"run", eval_dir}, {"mjcf_pose", mjcf_pose}, {"mjcf_out", mjcf_out}},
                          eval_overrides, true);
  } catch (const dexwrench::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return 3;
  }
  return 0;
}
