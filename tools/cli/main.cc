// dexwrench: task-oriented dexterous hand pose synthesis.
//
//   dexwrench plugins [NAME]               list plugins and their config keys
//   dexwrench gws --contacts FILE ...      sample the grasp wrench space boundary
//   dexwrench run PIPELINE.json [--set k=v] run a pipeline (experiments, synthesis)
//   dexwrench view RUN_DIR|TABLE.json       an HTML page of a run or an experiment table
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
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
  auto job = registry.create<dexwrench::Job>(*pipeline.json, path + ":");
  return job->run({registry, pipeline.path, pipeline.base_dir, quiet});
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    dexwrench::Registry registry;
    dexwrench::load_plugins(registry, dexwrench::default_plugin_dirs());
    if (*plugins) return dexwrench::cli::run_plugins(registry, plugin_name);
    if (*gws_cmd) return dexwrench::cli::run_gws(registry, gws);
    if (*run) return run_pipeline(registry, pipeline_path, overrides, quiet);
    if (*view_cmd) return dexwrench::cli::run_view(registry, view);
  } catch (const dexwrench::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return 3;
  }
  return 0;
}
