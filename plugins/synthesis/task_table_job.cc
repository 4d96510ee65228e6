#include "task_table_job.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "dexwrench/pipeline.h"
#include "dexwrench/registry.h"

namespace dexwrench {
namespace {

std::vector<std::string> strings_of(const nlohmann::json& list, const std::string& where) {
  std::vector<std::string> out;
  if (list.is_null()) return out;
  require(list.is_array(), where + ": expected an array of \"KEY.PATH=VALUE\" strings");
  for (std::size_t i = 0; i < list.size(); ++i) {
    require(list[i].is_string() && list[i].get<std::string>().find('=') != std::string::npos,
            index_path(where, i) + ": expected a \"KEY.PATH=VALUE\" string, got " + list[i].dump());
    out.push_back(list[i].get<std::string>());
  }
  return out;
}

std::string cell(double x, int decimals) {
  if (!std::isfinite(x)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  return buffer;
}

// The resolved pipeline of a cell, in its run folder (see `resume`).
constexpr const char* kCellSettings = ".dexwrench-cell.json";

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

std::vector<ConfigKey> TaskTableJob::keys() {
  return {string_key("name", "table", {}, "file names of the table (NAME.md, NAME.json)"),
          string_key("title", "", {}, "heading of the printed table"),
          required(json_key("tasks", "[{name, path: synthesis pipeline file}, ...] (columns)")),
          required(json_key("methods", "[{name, set: [\"KEY.PATH=VALUE\", ...]}, ...] (rows)")),
          json_key("set", "[\"KEY.PATH=VALUE\", ...] applied to every cell before the method's"),
          json_key("paper", "{method: {ss: [per task], average, t, M}}: the paper's figures, printed beside ours"),
          string_key("output", "results/table", {}, "folder of the cells' run folders and the table"),
          bool_key("resume", true,
                   "reuse a cell whose run folder was written with the same settings (a stopped table "
                   "goes on from its finished cells)")};
}

TaskTableJob::TaskTableJob(const Registry&, const Config& config)
    : name_(config.string("name")), title_(config.string("title")), output_(config.string("output")),
      resume_(config.boolean("resume")),
      set_(strings_of(config.json("set"), config.where("set"))) {
  const auto parse_list = [&](const std::string& key, bool needs_path) {
    const nlohmann::json& list = config.json(key);
    require(list.is_array() && !list.empty(), config.where(key) + ": expected a non-empty array");
    std::vector<Named> out;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string at = index_path(config.where(key), i);
      const Config c = Config::parse(list[i],
                                     {required(string_key("name", "", {}, "shown in the table")),
                                      string_key("path", "", {}, "pipeline file"), json_key("set", "overrides")},
                                     at, {});
      require(!needs_path || !c.string("path").empty(), child_path(at, "path") + ": expected a pipeline file");
      require(!needs_path || std::filesystem::exists(c.string("path")),
              child_path(at, "path") + ": " + c.string("path") + " does not exist");
      out.push_back({c.string("name"), c.string("path"), strings_of(c.json("set"), child_path(at, "set"))});
    }
    return out;
  };
  tasks_ = parse_list("tasks", true);
  methods_ = parse_list("methods", false);
  if (!config.json("paper").is_null()) {
    require(config.json("paper").is_object(), config.where("paper") + ": expected {method: {ss: [...], ...}}");
    paper_ = config.json("paper").dump();
  }
}

int TaskTableJob::run(const JobContext& context) {
  const nlohmann::json paper = paper_.empty() ? nlohmann::json::object() : nlohmann::json::parse(paper_);
  nlohmann::json rows = nlohmann::json::array();
  const std::size_t T = tasks_.size(), M = methods_.size();
  std::vector<double> ss(T * M, NAN), seconds(T * M, NAN), memory(T * M, NAN);
  bool unsimulated = false;
  std::set<std::string> backends;
  std::size_t reused = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t m = 0; m < M; ++m)
    for (std::size_t t = 0; t < T; ++t) {
      const std::string dir = output_ + "/" + tasks_[t].name + "/" + methods_[m].name;
      std::vector<std::string> overrides = set_;
      overrides.insert(overrides.end(), methods_[m].set.begin(), methods_[m].set.end());
      overrides.push_back("output=" + dir);
      overrides.push_back("name=" + tasks_[t].name + " " + methods_[m].name);
      const std::string at = context.pipeline_path + ": tasks[" + std::to_string(t) + "] x methods[" +
                             std::to_string(m) + "]";
      try {
        const Pipeline pipeline = load_pipeline(tasks_[t].path, overrides);
        // A cell is finished when its run folder holds the settings it was run with: the
        // resolved pipeline, written after the run (a killed cell has none).
        const std::string settings = pipeline.json->dump() + "\n";
        const std::string settings_file = dir + "/" + kCellSettings;
        std::error_code ec;
        if (resume_ && std::filesystem::exists(dir + "/" + kRunFolderMarker, ec) &&
            std::filesystem::exists(dir + "/summary.json", ec) && std::filesystem::exists(settings_file, ec) &&
            read_text_file(settings_file) == settings) {
          std::fprintf(stderr, "== %s / %s (%zu of %zu): finished earlier, reused (resume=false runs it again)\n",
                       tasks_[t].name.c_str(), methods_[m].name.c_str(), m * T + t + 1, M * T);
          ++reused;
        } else {
          std::fprintf(stderr, "== %s / %s (%zu of %zu)\n", tasks_[t].name.c_str(), methods_[m].name.c_str(),
                       m * T + t + 1, M * T);
          try {
            auto job = context.registry.create<Job>(*pipeline.json, tasks_[t].path + ":");
            job->run({context.registry, pipeline.path, pipeline.base_dir, true});
          } catch (const Error& e) {
            throw Error(attribute_error(pipeline, e.what()));
          }
          write_file_atomic(settings_file, settings);
        }
      } catch (...) {
        rethrow_with_context(at);
      }
      const nlohmann::json summary = read_json_file(dir + "/summary.json");
      // Without an evaluator (a build without MuJoCo, `--set evaluator=null`) the SS cell stays empty.
      const std::size_t i = m * T + t;
      if (summary["metrics"].contains("simulation_success"))
        ss[i] = summary["metrics"]["simulation_success"].get<double>();
      else
        unsimulated = true;
      seconds[i] = summary["timing"]["synthesis_seconds"].get<double>();
      // Memory: GPU memory the run allocated on the CUDA backend, else the process's peak RSS.
      const nlohmann::json& timing = summary["timing"];
      const bool gpu = timing.value("backend", std::string("cpu")) == "cuda";
      backends.insert(gpu ? "CUDA" : "CPU");
      memory[i] = gpu ? timing["cuda"].value("gpu_memory_mb", 0.0) : timing.value("peak_memory_mb", 0.0);
      rows.push_back({{"task", tasks_[t].name}, {"method", methods_[m].name}, {"ss", ss[i]},
                      {"epsilon_t", summary["metrics"]["epsilon_t_mean"]},
                      {"mp_mm", summary["metrics"]["penetration_mm_mean"]},
                      {"seconds", seconds[i]}, {"memory_mb", memory[i]},
                      {"batch", summary["batch"]}, {"run", dir}});
    }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The table: our row and the paper's below it, per method.
  std::string md = "## " + (title_.empty() ? name_ : title_) + "\n\n| method |";
  for (const auto& task : tasks_) md += " " + task.name + " |";
  md += " average SS | t per task (s) | peak memory (MB) |\n|---|";
  for (std::size_t t = 0; t < T + 3; ++t) md += "---|";
  md += "\n";
  for (std::size_t m = 0; m < M; ++m) {
    double sum = 0, time = 0, peak = 0;
    md += "| " + methods_[m].name + " |";
    for (std::size_t t = 0; t < T; ++t) {
      const std::size_t i = m * T + t;
      md += " " + cell(ss[i], 0) + " |";
      sum += ss[i];
      time += seconds[i];
      peak = std::max(peak, memory[i]);
    }
    const std::string average = cell(sum / T, 1);
    md += " " + (average.empty() ? "" : "**" + average + "**") + " | " + cell(time / T, 2) + " | " + cell(peak, 0) + " |\n";
    if (paper.contains(methods_[m].name)) {
      const nlohmann::json& p = paper[methods_[m].name];
      md += "| " + methods_[m].name + " (paper) |";
      const nlohmann::json per_task = p.value("ss", nlohmann::json::array());
      for (std::size_t t = 0; t < T; ++t)
        md += " " + (t < per_task.size() && per_task[t].is_number() ? cell(per_task[t].get<double>(), 0) : "") + " |";
      md += " " + (p.contains("average") ? cell(p["average"].get<double>(), 1) : "") + " | " +
            (p.contains("t") ? cell(p["t"].get<double>(), 1) + " (GPU)" : "") + " | " +
            (p.contains("M") ? cell(1024 * p["M"].get<double>(), 0) + " (GPU)" : "") + " |\n";
    }
  }
  std::string backend;
  for (const std::string& b : backends) backend += (backend.empty() ? "" : " and ") + b;
  char footer[768];
  std::snprintf(footer, sizeof footer,
                "\nSS: simulation success (%%) in MuJoCo (ours) and Isaac Gym (paper)%s. Ours: %s backend; "
                "the whole table took %.0f s%s. Peak memory: %s; the paper's: GPU memory.\n",
                unsimulated ? " (empty: these runs had no evaluator)" : "", backend.c_str(), total,
                reused ? (" (" + std::to_string(reused) + " cells reused from an earlier run)").c_str() : "",
                backends.count("CUDA") ? "the GPU memory the run allocated (cudaMalloc; the CUDA context, "
                                         "about 500 MB, is not counted)"
                                       : "the process's peak resident set up to that row (one process runs "
                                         "the table, so it only grows)");
  md += footer;
  make_dirs(output_);
  write_file_atomic(output_ + "/" + name_ + ".md", md);
  write_file_atomic(output_ + "/" + name_ + ".json",
                    nlohmann::json({{"title", title_.empty() ? name_ : title_}, {"rows", rows}, {"paper", paper},
                                    {"seconds", total}})
                            .dump(1) +
                        "\n");
  std::printf("%s\ntable written to %s/%s.md and .json\n", md.c_str(), output_.c_str(), name_.c_str());
  return 0;
}

}  // namespace dexwrench
