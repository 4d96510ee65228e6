// dexwrench: task-oriented dexterous hand pose synthesis.
//
//   dexwrench plugins [NAME]               list plugins and their config keys
//   dexwrench gws --contacts FILE ...      sample the grasp wrench space boundary
//   dexwrench run PIPELINE.json [--set k=v] run a pipeline (experiments, synthesis)
//   dexwrench dataset PIPELINE.json [--shard I/N] [--set k=v]  build (or resume) a grasp dataset
//   dexwrench view RUN_DIR|TABLE.json       an HTML page of a run or an experiment table
//   dexwrench eval RUN_DIR [--set k=v]     simulate a run's poses again (evaluator.mujoco)
//   dexwrench mjcf RUN_DIR --pose N --out F one pose's scene as MJCF, for MuJoCo's tools
//   dexwrench new energy|optimizer|contact NAME   a plugin project to start from
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <new>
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

// OpenMP threads that spin while they wait (libgomp's default) burn the cores a busy
// machine needs: with one competing process a run took 15-75x longer. libgomp reads
// its settings when it is loaded, before main, so the policy is set by running this
// program again with it, unless the user chose one (docs/reliability.md).
void apply_wait_policy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT") || std::getenv("DEXWRENCH_WAIT_POLICY_SET"))
    return;
  ::setenv("OMP_WAIT_POLICY", "passive", 1);
  ::setenv("DEXWRENCH_WAIT_POLICY_SET", "1", 1);  // once, even if the user's OMP_* variables change
  ::execv("/proc/self/exe", argv);
  // No /proc (not Linux?): go on with the default policy.
}

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// A first word that is no subcommand: name the nearest one (CLI11 only says that a
// subcommand is required).
bool unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::string word = argv[1];
  std::string nearest, all;
  std::size_t best = std::string::npos;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    const std::string& name = sub->get_name();
    if (name == word) return false;
    all += (all.empty() ? "" : ", ") + name;
    const std::size_t d = edit_distance(word, name);
    if (d < best) best = d, nearest = name;
  }
  std::fprintf(stderr, "error: unknown command '%s'", word.c_str());
  if (best <= 2) std::fprintf(stderr, "; did you mean '%s'?", nearest.c_str());
  std::fprintf(stderr, " (commands: %s; dexwrench --help)\n", all.c_str());
  return true;
}

// CLI11 says "Could not convert" for `--samples 1e9`: say what an integer option takes.
const CLI::Validator kWholeNumber(
    [](std::string& text) -> std::string {
      const std::size_t digits = text.find_first_not_of("0123456789", text[0] == '-' || text[0] == '+');
      if (!text.empty() && digits == std::string::npos && text.size() > (text[0] == '-' || text[0] == '+'))
        return "";
      return "expected a whole number written in digits (e.g. 100000), got '" + text + "'";
    },
    "INTEGER");

}  // namespace

int main(int argc, char** argv) {
  apply_wait_policy(argv);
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
  gws_cmd->add_option("--samples", gws.samples, "Number of directions K")->default_val(100000)->check(kWholeNumber);
  gws_cmd->add_option("--delta", gws.delta_deg, "Relaxation angle in degrees (0: exact)")
      ->default_val(15.0);
  gws_cmd->add_option("--seed", gws.seed, "Seed of the directions")->default_val(0)->check(kWholeNumber);
  gws_cmd->add_flag("--no-normalize", gws.no_normalize, "Switch contact position normalization off");
  gws_cmd->add_option("--backend", gws.backend, "cpu or cuda")
      ->check(CLI::IsMember({"cpu", "cuda"}));
  gws_cmd->add_flag("--npy", gws.npy, "Also write OUT.directions.npy and OUT.points.npy ([K, 6])");
  auto* tws_option = gws_cmd->add_option("--tws", gws.tws, "Task wrench direction fx,fy,fz,tx,ty,tz: also Eq. 3's epsilon_t")
                         ->delimiter(',')
                         ->expected(6);
  gws_cmd->add_option("--gamma", gws.gamma_deg, "Half-angle of the task wrench space in degrees (with --tws)")
      ->default_val(180.0)
      ->needs(tws_option);
  gws_cmd->add_option("--out", gws.out, "Output JSON")->required();

  std::string pipeline_path;
  std::vector<std::string> overrides;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "Run a pipeline file");
  run->add_option("pipeline", pipeline_path, "Pipeline JSON")->required();
  run->add_option("--set", overrides, "Override a pipeline value: KEY.PATH=VALUE (repeatable)");
  run->add_flag("--quiet,-q", quiet, "No progress output");

  std::string shard;
  auto* dataset = app.add_subcommand("dataset", "Build a grasp dataset (job.dataset; resumes after a kill; "
                                                "`mpirun -np N dexwrench dataset ...` spreads it over N ranks)");
  dataset->add_option("pipeline", pipeline_path, "Dataset pipeline JSON")->required();
  dataset->add_option("--shard", shard, "I/N: make only the objects whose index % N == I (a job array's task)");
  dataset->add_option("--set", overrides, "Override a pipeline value: KEY.PATH=VALUE (repeatable)");
  dataset->add_flag("--quiet,-q", quiet, "No progress output");

  dexwrench::cli::ViewOptions view;
  auto* view_cmd = app.add_subcommand("view", "Write an HTML page of a run folder or of an experiment table");
  view_cmd->add_option("input", view.input, "Run folder (summary.json, .npy) or table JSON {\"rows\": [...]}")
      ->required();
  view_cmd->add_option("--out", view.out, "Output HTML (default RUN_DIR/view.html, TABLE.html)");
  view_cmd->add_option("--pose", view.pose, "Pose shown first (0-based)")->default_val(0)->check(kWholeNumber);
  view_cmd->add_option("--gws-samples", view.gws_samples, "GWS directions per pose in the wrench views")
      ->default_val(2000)->check(kWholeNumber);
  view_cmd->add_option("--seed", view.seed, "Seed of those directions")->default_val(0)->check(kWholeNumber);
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
  mjcf_cmd->add_option("--pose", mjcf_pose, "Pose index (0-based)")->default_val(0)->check(kWholeNumber);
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

  if (unknown_subcommand(app, argc, argv)) return 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line mistake exits 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*new_cmd) return dexwrench::cli::run_new(new_options);  // needs no plugins
    dexwrench::Registry registry;
    dexwrench::load_plugins(registry, dexwrench::default_plugin_dirs());
    if (*plugins) return dexwrench::cli::run_plugins(registry, plugin_name);
    if (*gws_cmd) return dexwrench::cli::run_gws(registry, gws);
    if (*run) return run_pipeline(registry, pipeline_path, overrides, quiet);
    if (*dataset) {
      if (!shard.empty()) overrides.push_back("shard=" + shard);
      return run_pipeline(registry, pipeline_path, overrides, quiet);
    }
    if (*view_cmd) return dexwrench::cli::run_view(registry, view);
    if (*eval_cmd) return run_evaluate(registry, {{"run", eval_dir}}, eval_overrides, quiet);
    if (*mjcf_cmd)
      return run_evaluate(registry, {{"run", eval_dir}, {"mjcf_pose", mjcf_pose}, {"mjcf_out", mjcf_out}},
                          eval_overrides, true);
  } catch (const dexwrench::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (the estimate before the run did not foresee it); "
                         "try a smaller batch or --samples\n");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return 3;
  }
  return 0;
}
