#include "synthesis_job.h"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <malloc.h>
#include <nlohmann/json.hpp>
#include <random>
#include <sys/resource.h>
#include <time.h>

#include "dexwrench/cuda.h"
#include "dexwrench/energy.h"
#include "dexwrench/error.h"
#include "dexwrench/gws.h"
#include "dexwrench/hand_source.h"
#include "dexwrench/io.h"
#include "dexwrench/pipeline.h"
#include "dexwrench/object_source.h"
#include "dexwrench/parallel.h"
#include "dexwrench/progress.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "squeeze.h"
#include "cuda_synthesis_problem.h"

namespace dexwrench {
namespace {

nlohmann::json or_default(const nlohmann::json& block, nlohmann::json fallback) {
  return block.is_null() ? fallback : block;
}

// File names made absolute, so that a run folder can be re-evaluated from anywhere.
void absolute_paths(nlohmann::json& json) {
  if (json.is_array())
    for (auto& item : json) absolute_paths(item);
  if (!json.is_object()) return;
  for (auto item : json.items()) {
    const std::string& key = item.key();
    const bool is_path = key == "path" || (key.size() > 5 && key.compare(key.size() - 5, 5, "_path") == 0);
    if (is_path && item.value().is_string())
      item.value() = std::filesystem::absolute(item.value().get<std::string>()).lexically_normal().string();
    else
      absolute_paths(item.value());
  }
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU time of the process (all its threads), for timings on a shared machine.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Folder of one object in a multi-object output: "007_mug" (the index keeps names unique).
std::string target_folder(std::int64_t index, const std::string& name) {
  char prefix[16];
  std::snprintf(prefix, sizeof prefix, "%03lld_", static_cast<long long>(index));
  std::string folder = prefix;
  for (char c : name) folder += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return folder;
}

// Appends each energy's weighted mean over rows [begin, begin + count) of costs [E][rows].
void add_term_means(const std::vector<WeightedEnergy>& energies, const std::vector<double>& costs,
                    std::int64_t rows, std::int64_t begin, std::int64_t count, std::int64_t iteration,
                    std::vector<double>& means, std::vector<double>& iterations) {
  for (std::size_t e = 0; e < energies.size(); ++e) {
    double sum = 0;
    for (std::int64_t b = begin; b < begin + count; ++b) sum += costs[e * rows + b];
    means.push_back(energies[e].weight * sum / std::max<std::int64_t>(count, 1));
  }
  iterations.push_back(static_cast<double>(iteration));
}

// The optimizer's progress on the terminal, and a record of the energy terms every
// kTermEvery iterations (where the optimizer moves the whole batch together); the
// recording's time is kept apart from the synthesis time.
class OptimizationProgress {
 public:
  static constexpr std::int64_t kTermEvery = 10;
  OptimizationProgress(std::string label, bool quiet, std::function<void(const OptimizerProgress&)> record)
      : label_(std::move(label)), quiet_(quiet), record_(std::move(record)), bar_(label_, 1, quiet) {}
  std::function<void(const OptimizerProgress&)> callback() {
    return [this](const OptimizerProgress& p) {
      if (last_done_ == 0 && p.total > 0) bar_ = Progress(label_, p.total, quiet_);
      bar_.advance(p.done - last_done_);
      last_done_ = p.done;
      if (p.done % kTermEvery == 0 || p.done == p.total) {
        const auto start = std::chrono::steady_clock::now();
        const double cpu = process_cpu_seconds();
        record_(p);
        recording_ += seconds_since(start);
        recording_cpu_ += process_cpu_seconds() - cpu;
      }
    };
  }
  void finish() { bar_.finish(); }
  double recording_seconds() const { return recording_; }
  double recording_cpu_seconds() const { return recording_cpu_; }

 private:
  std::string label_;
  bool quiet_;
  std::function<void(const OptimizerProgress&)> record_;
  Progress bar_;
  std::int64_t last_done_ = 0;
  double recording_ = 0;
  double recording_cpu_ = 0;
};

// Every energy learns what the run is about; errors name the energy's place (and `suffix`).
void prepare_energies(std::vector<WeightedEnergy>& energies, const SynthesisSetup& setup, const std::string& where,
                      const std::string& suffix) {
  for (std::size_t e = 0; e < energies.size(); ++e) {
    try {
      energies[e].energy->prepare(setup);
    } catch (...) {
      rethrow_with_context(where + ": energies[" + std::to_string(e) + "]" + suffix);
    }
  }
}

}  // namespace

SynthesisJob::SynthesisJob(const Registry& registry, const Config& config, bool load_objects)
    : name_(config.string("name")),
      output_(config.string("output")),
      batch_(config.integer("batch")),
      seed_(static_cast<std::uint64_t>(config.integer("seed"))) {
  registry_ = &registry;
  // The backend: "auto" takes the GPU when this build and machine have one.
  const std::string backend = config.string("backend");
  use_cuda_ = backend == "cuda" || (backend == "auto" && cuda_available());
  fall_back_ = backend == "auto";
  require(!(backend == "cuda" && !cuda_available()),
          config.where("backend") + ": \"cuda\" asked for, but " + cuda_device_description() +
              " (use \"cpu\" or \"auto\")");

  // The hand and the object, with its query structures.
  kinematics_ = std::make_unique<Kinematics>(
      registry.create<HandSource>(config.json("hand"), config.where("hand"))->load(), config.where("hand"));
  const std::vector<TriangleMesh> meshes =
      load_objects ? registry.create<ObjectSource>(config.json("object"), config.where("object"))->meshes()
                   : std::vector<TriangleMesh>{};
  const auto mesh_count = static_cast<std::int64_t>(meshes.size());
  const std::int64_t first = config.integer("object_index");
  require(!load_objects || first < mesh_count, config.where("object_index") + ": the object block yields " +
                                  std::to_string(mesh_count) + " mesh(es), index " + std::to_string(first) +
                                  " is out of range");
  // object_count 0: every mesh from object_index on.
  const std::int64_t count = !load_objects                          ? 0
                             : config.integer("object_count") == 0 ? mesh_count - first
                                                                   : config.integer("object_count");
  require(first + count <= mesh_count, config.where("object_count") + ": objects " + std::to_string(first) + ".." +
                                           std::to_string(first + count - 1) + " asked for, but the object block yields " +
                                           std::to_string(mesh_count) + " mesh(es)");
  // Default queries: exact for contacts, a 64-cell distance grid for the many sphere centres;
  // on the GPU the plugin with CUDA kernels (the GPU path needs none of the CPU-only plugins),
  // which also fills the grid there.
  nlohmann::json default_geometry = {{"type", use_cuda_ ? "geometry.bvh" : "geometry.embree"},
                                     {"sdf_resolution", 64},
                                     {"sdf_padding", 0.03}};
  if (use_cuda_) default_geometry["grid_fill"] = "cuda";
  const nlohmann::json geometry_block = or_default(config.json("geometry"), default_geometry);
  builder_ = registry.create<GeometryBuilder>(geometry_block, config.where("geometry"));
  meter_ = registry.create<PenetrationMeter>(
      or_default(config.json("penetration"), {{"type", use_cuda_ ? "penetration.bvh" : "penetration.fcl"}}),
      config.where("penetration"));
  for (std::int64_t k = first; k < first + count; ++k) targets_.push_back(make_target(k, meshes[k]));

  // The task: TWS, fingers, friction, initialization (keys checked by synthesis_keys()).
  const Config& t = config.object("task");
  const std::string task_at = config.where("task");
  if (!t.json("articulation").is_null()) {
    const Config& a = t.object("articulation");
    articulation_.type = a.string("type");
    const auto& axis = a.numbers("axis");
    const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    require(norm > 1e-9, a.where("axis") + ": expected a non-zero axis");
    for (int c = 0; c < 3; ++c) articulation_.axis[c] = axis[c] / norm, articulation_.anchor[c] = a.numbers("anchor")[c];
  }
  try {
    tws_ = make_tws(t.object("tws").numbers("w"), t.object("tws").number("gamma_deg"));
  } catch (...) {
    rethrow_with_context(t.where("tws"));
  }
  const nlohmann::json& fingers = t.json("fingers");
  if (fingers == "all") {  // every finger of the hand, in its own order
    for (const HandFinger& f : kinematics_->model().fingers) finger_names_.push_back(f.name);
  } else {
    require(fingers.is_array() && !fingers.empty(),
            child_path(task_at, "fingers") + ": expected \"all\" or a non-empty array of finger names");
    for (const auto& f : fingers) {
      require(f.is_string(), child_path(task_at, "fingers") + ": expected finger names (strings)");
      finger_names_.push_back(f.get<std::string>());
    }
  }
  fingers_ = find_fingers(kinematics_->model(), finger_names_, child_path(task_at, "fingers"));
  friction_ = {t.number("mu"), t.number("mu2")};
  init_ = parse_init(t.json("init"), child_path(task_at, "init"));

  // The contact model of the task energy, and its exact twin for the metrics.
  nlohmann::json contact = or_default(config.json("contact"), {{"type", "contact.pcf"}, {"delta_deg", 15}});
  contact_ = registry.create<ContactModel>(contact, config.where("contact"));
  try {
    contact_->check(friction_);
  } catch (...) {
    rethrow_with_context(task_at);
  }
  contact["delta_deg"] = 0;
  exact_contact_ = registry.create<ContactModel>(contact, config.where("contact"));
  const Config& gws = config.object("gws");
  squeeze_.depth = config.number("squeeze");
  squeeze_.balance = config.boolean("squeeze_balance");
  squeeze_.force = config.number("squeeze_force");
  squeeze_.kp = config.number("squeeze_kp");
  squeeze_.mu = 0.5 * friction_.mu;  // internal forces use half the friction: the rest is for the loads
  restarts_ = static_cast<int>(config.integer("restarts"));
  restart_imbalance_ = config.number("restart_imbalance");
  require(restarts_ == 0 || tws_.gamma >= M_PI - 1e-9,
          config.where("restarts") + ": restarts need a force-closure task (task.tws.gamma_deg 180): they start "
          "again the poses whose squeeze cannot balance");
  samples_ = gws.integer("samples");
  normalize_ = gws.boolean("normalize");
  metric_samples_ = gws.integer("metric_samples");
  epsilon_support_ = gws.boolean("epsilon_support");
  touch_threshold_ = gws.number("touch_threshold");
  squeeze_.touch_threshold = touch_threshold_;

  // Energies with their weights (the weight is the composer's key, not the energy's).
  const nlohmann::json& energies = config.json("energies");
  require(energies.is_array() && !energies.empty(), config.where("energies") + ": expected a non-empty array");
  for (std::size_t i = 0; i < energies.size(); ++i) {
    const std::string at = index_path(config.where("energies"), i);
    nlohmann::json block = energies[i];
    require(block.is_object(), at + ": expected an energy block {\"type\": ..., \"weight\": ...}");
    double weight = 1;
    if (block.contains("weight")) {
      const auto& w = block["weight"];
      require(w.is_number() && std::isfinite(w.get<double>()) && w.get<double>() >= 0,
              child_path(at, "weight") + ": expected a number >= 0, got " + w.dump());
      weight = w.get<double>();
      block.erase("weight");
    }
    WeightedEnergy energy{block.value("type", std::string()), weight, registry.create<Energy>(block, at)};
    energies_.push_back(std::move(energy));
    energy_blocks_.push_back(block.dump());
    energy_paths_.push_back(at);
  }
  optimizer_ = registry.create<Optimizer>(or_default(config.json("optimizer"), {{"type", "optimizer.greedy_gd"}}),
                                          config.where("optimizer"));
  if (use_cuda_ && !optimizer_->has_cuda()) {
    require(fall_back_, config.where("optimizer") + ": this optimizer has no CUDA backend (optimizer.greedy_gd "
                                                    "has; or use \"backend\": \"cpu\" or \"auto\")");
    use_cuda_ = false;  // "auto": the CPU
  }
  if (!config.json("evaluator").is_null())
    evaluator_ = registry.create<Evaluator>(config.json("evaluator"), config.where("evaluator"));
  // What built this run, so that `dexwrench eval` and `dexwrench view` can rebuild it.
  nlohmann::json settings;
  for (const char* key : {"hand", "object", "geometry", "penetration", "task", "contact", "gws", "energies",
                          "optimizer", "evaluator"})
    if (!config.json(key).is_null()) settings[key] = config.json(key);
  settings["object_index"] = first;
  settings["batch"] = batch_;
  settings["seed"] = seed_;
  absolute_paths(settings);
  settings_ = settings.dump();
}

SynthesisJob::Target SynthesisJob::make_target(std::int64_t index, TriangleMesh mesh) const {
  Target target;
  target.index = index;
  target.mesh = std::move(mesh);
  // Fingers touch the moving part; spheres keep clear of the fixed surroundings too.
  const TriangleMesh moving = moving_part(target.mesh);
  target.geometry = builder_->build(moving);
  if (moving.triangle_count() != target.mesh.triangle_count()) target.surroundings = builder_->build(target.mesh);
  target.penetration = meter_->build(target.mesh);
  return target;
}

SynthesisSetup SynthesisJob::make_setup() const {
  const Kinematics& kin = *kinematics_;
  SynthesisSetup setup{kin.model(), kin, fingers_, tws_, friction_, *contact_, *directions_, normalize_};
  if (targets_.size() == 1) {  // energies that query the object themselves serve one object
    setup.object = &targets_.front().mesh;
    setup.geometry = targets_.front().geometry.get();
  }
  return setup;
}

void SynthesisJob::prepare(const std::string& where) {
  where_ = where;
  // Every energy learns what the run is about.
  directions_ = std::make_unique<Directions>(sample_directions(samples_, seed_));
  metric_directions_ = std::make_unique<Directions>(sample_directions(metric_samples_, seed_ + 1));
  task_epsilon_ = std::make_unique<TaskEpsilon>(*metric_directions_, tws_);
  prepare_energies(energies_, make_setup(), where, "");
}

std::vector<SynthesisJob::Optimized> SynthesisJob::optimize(const std::vector<Target>& targets,
                                                            const std::vector<std::uint64_t>& seeds,
                                                            const JobContext& context, nlohmann::json& cuda_timing) {
  const Kinematics& kin = *kinematics_;
  require(directions_ != nullptr, "job.synthesis: optimize before prepare (internal)");
  const SynthesisSetup setup = make_setup();
  std::vector<Optimized> results(targets.size());
  parallel_for(static_cast<std::int64_t>(targets.size()), [&](std::int64_t t) {
    results[t].q = initial_poses(kin, targets[t].mesh, init_, batch_, seeds[t]);
    results[t].q_init = results[t].q;
  });
  cuda_timing = nullptr;
  if (use_cuda_ && !optimize_on_cuda(context, setup, targets, results, cuda_timing)) {
    use_cuda_ = false;
    cuda_timing = nullptr;  // "auto" fell back: no GPU timings in the summaries
  }
  if (!use_cuda_) optimize_on_cpu(context, targets, results);
  nlohmann::json rounds = restart_unbalanced(context, setup, targets, seeds, results);
  if (use_cuda_ && !rounds.empty()) cuda_timing["restarts"] = std::move(rounds);
  return results;
}

int SynthesisJob::run(const JobContext& context) {
  // Refused before the work, not after: an output that is not a run folder of ours.
  const std::string output_where = context.pipeline_path + ": output";
  check_run_folder_replaceable(output_, output_where);
  prepare(context.pipeline_path);
  if (!use_cuda_) check_cpu_memory(context.pipeline_path + ": batch");
  // Synthesis: the same seed on every object, so that each object's poses are those of
  // a run on that object alone (on the CPU exactly, on the GPU within float precision).
  nlohmann::json cuda_timing;
  const std::vector<Optimized> results =
      optimize(targets_, std::vector<std::uint64_t>(targets_.size(), seed_), context, cuda_timing);
  // Of the whole job: on the GPU one optimization for all objects, on the CPU one each.
  double seconds = use_cuda_ ? results.front().seconds : 0.0;
  if (!use_cuda_)
    for (const Optimized& result : results) seconds += result.seconds;

  // The output, written whole under a temporary name and then renamed: one run folder,
  // or with several objects one per object and their index (objects.json).
  const std::string tmp_dir = begin_run_folder(output_, output_where);
  const bool several = targets_.size() > 1;
  try {
    nlohmann::json index = nlohmann::json::array();
    for (std::size_t t = 0; t < targets_.size(); ++t) {
      const Target& target = targets_[t];
      const std::string folder = several ? target_folder(target.index, target.mesh.name) : "";
      const std::string dir = several ? tmp_dir + "/" + folder : tmp_dir;
      if (several) {
        make_dirs(dir);
        write_file_atomic(dir + "/" + kRunFolderMarker, "A dexwrench run folder (one object of " + output_ + ").\n");
      }
      nlohmann::json metrics = write_run(target, results[t], cuda_timing, dir, context);
      index.push_back({{"object", target.mesh.name}, {"object_index", target.index}, {"folder", folder},
                       {"metrics", std::move(metrics)}});
    }
    if (several)
      write_file_atomic(tmp_dir + "/objects.json",
                        nlohmann::json{{"name", name_}, {"pipeline", context.pipeline_path},
                                       {"backend", use_cuda_ ? "cuda" : "cpu"}, {"batch_per_object", batch_},
                                       {"synthesis_seconds", seconds}, {"objects", index}}
                                .dump(1) + "\n");
  } catch (...) {
    remove_quietly(tmp_dir);  // never a half-written output
    throw;
  }
  commit_run_folder(tmp_dir, output_, output_where);
  if (several)
    std::printf("%s: %zu objects x %lld poses in %.2f s (%s backend); run folders under %s (index: objects.json)\n",
                name_.c_str(), targets_.size(), static_cast<long long>(batch_), seconds, use_cuda_ ? "cuda" : "cpu",
                output_.c_str());
  else
    std::printf("  run folder: %s\n", output_.c_str());
  return 0;
}

namespace {

// Bytes the heap holds now (small blocks and large mmap'd ones).
double heap_in_use() {
  const struct mallinfo2 info = ::mallinfo2();
  return static_cast<double>(info.uordblks) + static_cast<double>(info.hblkhd);
}

}  // namespace

// The memory of a CPU run grows with the batch: each pose has its kinematics, queries,
// energy terms and gradients in the problem and in the recorder, plus the optimizer's
// vectors and the results. Rather than a formula that would drift from the code, a probe
// measures what one evaluation of a few poses allocates, and the batch is scaled from it
// (an overestimate: the probe's fixed costs count as per-pose ones).
void SynthesisJob::check_cpu_memory(const std::string& where) {
  constexpr std::int64_t kProbe = 8;
  if (batch_ <= kProbe) return;
  const Kinematics& kin = *kinematics_;
  const Target& target = targets_.front();
  const double before = heap_in_use();
  double per_pose = 0;
  {
    SynthesisProblem probe(kin, fingers_, *target.geometry, energies_, kProbe, target.surroundings.get());
    std::vector<double> q = initial_poses(kin, target.mesh, init_, kProbe, seed_);
    std::vector<double> cost(kProbe), grad(kProbe * probe.tangent_dim());
    probe.evaluate(q.data(), cost.data(), grad.data(), nullptr);
    per_pose = (heap_in_use() - before) / kProbe;
  }
  // The problem and the recorder; the optimizer's state and the poses kept (q, q_init,
  // the results), generously 64 vectors of the pose's size.
  const double bytes_per_pose = 2 * per_pose + 64.0 * 8.0 * kin.q_size();
  const double bytes = bytes_per_pose * static_cast<double>(batch_) * static_cast<double>(targets_.size());
  char hint[160];
  std::snprintf(hint, sizeof hint, "about %.0f kB a pose: use a smaller batch (e.g. batch=%lld)",
                bytes_per_pose / 1e3,
                static_cast<long long>(std::max(1.0, 0.5 * static_cast<double>(memory_available()) /
                                                        (bytes_per_pose * static_cast<double>(targets_.size())))));
  require_memory(bytes, where + " " + std::to_string(batch_) + (targets_.size() > 1 ? " per object" : ""), hint);
}

void SynthesisJob::optimize_on_cpu(const JobContext& context, const std::vector<Target>& targets,
                                   std::vector<Optimized>& out) {
  const Kinematics& kin = *kinematics_;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const Target& target = targets[t];
    Optimized& result = out[t];
    // Each target's own count of poses (a restart round redoes some of each).
    const std::int64_t B = static_cast<std::int64_t>(result.q.size()) / kin.q_size();
    if (B == 0) continue;
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_seconds();
    // An object the energies were not prepared with gets energies of its own (part of the synthesis' time).
    if (make_setup().object != &target.mesh) result.energies = energies_for(target);
    std::vector<WeightedEnergy>& energies = result.energies.empty() ? energies_ : result.energies;
    SynthesisProblem problem(kin, fingers_, *target.geometry, energies, B, target.surroundings.get());
    // The energy terms are recorded with a second problem, so the optimizer's own state is untouched.
    SynthesisProblem recorder(kin, fingers_, *target.geometry, energies, B, target.surroundings.get());
    std::vector<double> scratch(B);
    const auto record = [&](const double* q, std::int64_t iteration) {
      recorder.evaluate(q, scratch.data(), nullptr, nullptr);
      add_term_means(energies, recorder.energy_costs(), B, 0, B, iteration, result.term_means, result.term_iterations);
    };
    record(result.q.data(), 0);
    OptimizationProgress progress(name_ + ": optimizing" + (targets.size() > 1 ? " " + target.mesh.name : ""),
                                  context.quiet, [&](const OptimizerProgress& p) {
                                    if (p.q) record(p.q, p.done);
                                  });
    result.report = optimizer_->minimize(problem, result.q.data(), progress.callback());
    progress.finish();
    result.seconds = seconds_since(start) - progress.recording_seconds();
    result.cpu_seconds = process_cpu_seconds() - cpu_start - progress.recording_cpu_seconds();
    result.report.seconds = result.seconds;
  }
}

bool SynthesisJob::optimize_on_cuda(const JobContext& context, const SynthesisSetup& setup,
                                    const std::vector<Target>& targets, std::vector<Optimized>& out,
                                    nlohmann::json& timing) {
  const Kinematics& kin = *kinematics_;
  const int D = kin.q_size();
  // Each target's poses are rows [first[t], first[t] + count[t]) of the launch; a target
  // with none (a restart round with nothing to redo there) is left out of it.
  std::vector<std::int64_t> first(targets.size()), count(targets.size());
  std::int64_t N = 0;
  std::vector<ObjectGroup> groups;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const Target& target = targets[t];
    first[t] = N;
    count[t] = static_cast<std::int64_t>(out[t].q.size()) / D;
    N += count[t];
    if (count[t] > 0)
      groups.push_back({target.geometry.get(), target.surroundings ? target.surroundings.get() : target.geometry.get(),
                        count[t], &target.mesh});
  }
  if (N == 0) return true;
  const auto start_setup = std::chrono::steady_clock::now();
  // A launch of one object the energies were not prepared with (a dataset batch of one
  // object) gets energies of its own, as on the CPU (part of the setup time). A launch of
  // several shares the job's energies: those that read the object themselves (DexGraspNet's)
  // find each pose's object in the setup the problem gives their prepare_cuda
  // (SynthesisSetup::objects).
  std::vector<WeightedEnergy>* energies = &energies_;
  SynthesisSetup launch_setup = setup;
  if (groups.size() == 1) {
    const std::size_t t = static_cast<std::size_t>(
        std::find_if(count.begin(), count.end(), [](std::int64_t c) { return c > 0; }) - count.begin());
    if (setup.object != &targets[t].mesh) {
      if (out[t].energies.empty()) out[t].energies = energies_for(targets[t]);
      energies = &out[t].energies;
      launch_setup.object = &targets[t].mesh;
      launch_setup.geometry = targets[t].geometry.get();
    }
  }
  // The device side, once: CUDA context, hand tables, every object's query structures, buffers.
  device_reset_peak();
  std::unique_ptr<CudaSynthesisProblem> problem;
  try {
    problem = std::make_unique<CudaSynthesisProblem>(kin, fingers_, groups, *energies, launch_setup);
    problem->reserve(N);
  } catch (const Error& e) {
    // "auto": a part without a CUDA path (an energy, the geometry) keeps the run on the CPU.
    if (!fall_back_) throw;
    std::fprintf(stderr, "%s: backend auto: staying on the CPU (%s)\n", name_.c_str(), e.what());
    return false;
  }
  std::vector<float> q_host;
  for (const Optimized& result : out) q_host.insert(q_host.end(), result.q.begin(), result.q.end());
  DeviceArray<float> q_device, cost(N);
  q_device.upload(q_host);
  timing["setup_seconds"] = seconds_since(start_setup);
  const auto record = [&](const float* q, std::int64_t iteration) {
    problem->evaluate(q, N, cost.data(), nullptr);
    const std::vector<double> costs = problem->energy_costs_host();
    for (std::size_t t = 0; t < targets.size(); ++t)
      if (count[t] > 0)
        add_term_means(*energies, costs, N, first[t], count[t], iteration, out[t].term_means, out[t].term_iterations);
  };
  record(q_device.data(), 0);
  OptimizationProgress progress(name_ + ": optimizing", context.quiet, [&](const OptimizerProgress& p) {
    if (p.device_q) record(p.device_q, p.done);
  });

  // Every stage on the device; the poses come back once, at the end.
  const auto start = std::chrono::steady_clock::now();
  OptimizerReport report;
  try {
    report = optimizer_->minimize_cuda(*problem, q_device.data(), progress.callback());
  } catch (const Error& e) {
    // "auto": a failure on the device (out of memory for the line search's rows, say) runs
    // the job on the CPU from the same initial poses.
    if (!fall_back_) throw;
    progress.finish();
    std::fprintf(stderr, "%s: backend auto: the GPU run failed, running on the CPU (%s)\n", name_.c_str(), e.what());
    for (Optimized& result : out) result.term_means.clear(), result.term_iterations.clear();
    // The GPU run has moved the energies' random state (proposals): the CPU starts from a
    // fresh one, as a run on the CPU alone would.
    for (std::size_t t = 0; t < targets.size(); ++t)
      if (count[t] > 0) out[t].energies = energies_for(targets[t]);
    return false;
  }
  q_host = q_device.download(q_host.size());
  progress.finish();
  const double seconds = seconds_since(start) - progress.recording_seconds();
  timing["device"] = cuda_device_description();
  timing["gpu_memory_mb"] = static_cast<double>(device_bytes_peak()) / (1024.0 * 1024.0);
  timing["gpu_card_memory_mb"] = static_cast<double>(device_card_bytes_in_use()) / (1024.0 * 1024.0);
  timing["iteration_ms"] = report.iterations > 0 ? 1e3 * seconds / report.iterations : 0.0;
  timing["poses_in_batch"] = N;
  // Where an evaluation's time goes (device events at the final poses, after the run):
  // the gradient at the N poses, and the costs of all the line search's candidates at once.
  for (const bool gradient : {true, false}) {
    const std::int64_t rows = gradient ? N : problem->reserved_rows();
    nlohmann::json stages = nlohmann::json::object();
    for (const auto& [stage, ms] : problem->time_stages(q_device.data(), rows, gradient, 20)) stages[stage] = ms;
    timing[gradient ? "stages_ms_with_gradient" : "stages_ms_cost_only"] = stages;
    timing[gradient ? "stages_rows_with_gradient" : "stages_rows_cost_only"] = rows;
  }
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const auto begin = q_host.begin() + static_cast<std::ptrdiff_t>(first[t] * D);
    std::copy(begin, begin + count[t] * D, out[t].q.begin());
    out[t].report = report;  // one optimization over the whole batch
    out[t].seconds = seconds;
    out[t].report.seconds = seconds;
  }
  return true;
}

std::vector<std::int64_t> SynthesisJob::unbalanced_poses(const Target& target, const std::vector<double>& poses,
                                                         const std::vector<std::int64_t>& candidates) const {
  const Kinematics& kin = *kinematics_;
  const int D = kin.q_size();
  const auto B = static_cast<std::int64_t>(candidates.size());
  if (B == 0) return {};
  std::vector<double> q(B * D);
  for (std::int64_t j = 0; j < B; ++j) std::copy_n(&poses[D * candidates[j]], D, &q[D * j]);
  // The squeeze needs the contacts alone: kinematics and the object's queries, no energies
  // (the same queries as the synthesis problem's).
  const int m = static_cast<int>(fingers_.size());
  KinematicsState state;
  kin.forward(q.data(), static_cast<int>(B), fingers_, state);
  std::vector<SurfacePoint> queries(m * B);
  target.geometry->query(state.contacts.data(), m * B, queries.data(), false);
  std::vector<double> pregrasp, squeeze, imbalance;
  squeeze_poses(kin, fingers_, queries, q, B, squeeze_, pregrasp, squeeze, &imbalance);
  std::vector<std::int64_t> out;
  for (std::int64_t j = 0; j < B; ++j)
    if (!(imbalance[j] <= restart_imbalance_)) out.push_back(candidates[j]);
  return out;
}

nlohmann::json SynthesisJob::restart_unbalanced(const JobContext& context, const SynthesisSetup& setup,
                                                const std::vector<Target>& targets,
                                                const std::vector<std::uint64_t>& seeds,
                                                std::vector<Optimized>& results) {
  const Kinematics& kin = *kinematics_;
  const int D = kin.q_size();
  // The first round checks every pose; a later one only those the round before started
  // again (the others have not moved, so they still balance).
  std::vector<std::vector<std::int64_t>> check(targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t) {
    check[t].resize(results[t].q.size() / D);
    for (std::size_t b = 0; b < check[t].size(); ++b) check[t][b] = static_cast<std::int64_t>(b);
  }
  nlohmann::json rounds = nlohmann::json::array();  // where each round's time went
  for (int round = 1; round <= restarts_; ++round) {
    std::vector<std::vector<std::int64_t>> redo(targets.size());
    // Objects in parallel: each check has its own kinematics and queries.
    const auto start = std::chrono::steady_clock::now();
    parallel_for(static_cast<std::int64_t>(targets.size()),
                 [&](std::int64_t t) { redo[t] = unbalanced_poses(targets[t], results[t].q, check[t]); });
    rounds.push_back({{"checked_seconds", seconds_since(start)}});
    std::int64_t total = 0;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      results[t].restarted.push_back(static_cast<std::int64_t>(redo[t].size()));
      total += static_cast<std::int64_t>(redo[t].size());
    }
    rounds.back()["poses"] = total;
    if (total == 0) break;
    if (!context.quiet)
      std::printf("%s: restart %d of %d: %lld poses whose squeeze cannot balance start again\n", name_.c_str(), round,
                  restarts_, static_cast<long long>(total));
    // Fresh initial poses from a seed of this round's own (derived from the target's seed:
    // job.synthesis gives every object the same), as many as each target has to redo.
    // (A hashed seed: seed + k x golden ratio would replay the first run's poses k on.)
    std::vector<Optimized> again(targets.size());
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const std::uint64_t seed =
          mix_seed(mix_seed(seeds[t], 0x7265737461727473ull), static_cast<std::uint64_t>(round));
      again[t].q = initial_poses(kin, targets[t].mesh, init_, static_cast<std::int64_t>(redo[t].size()), seed);
      again[t].q_init = again[t].q;
    }
    nlohmann::json timing;
    const auto start_round = std::chrono::steady_clock::now();
    if (!(use_cuda_ && optimize_on_cuda(context, setup, targets, again, timing))) optimize_on_cpu(context, targets, again);
    rounds.back()["optimize_seconds"] = seconds_since(start_round);
    if (timing.is_object()) rounds.back()["iteration_ms"] = timing.value("iteration_ms", 0.0);
    for (std::size_t t = 0; t < targets.size(); ++t) {
      for (std::size_t j = 0; j < redo[t].size(); ++j) {
        const std::int64_t b = redo[t][j];
        std::copy_n(&again[t].q[D * j], D, &results[t].q[D * b]);
        std::copy_n(&again[t].q_init[D * j], D, &results[t].q_init[D * b]);
      }
      results[t].seconds += again[t].seconds;
      results[t].cpu_seconds += again[t].cpu_seconds;
      results[t].report.seconds = results[t].seconds;
    }
    check = std::move(redo);
  }
  return rounds;
}

std::vector<WeightedEnergy> SynthesisJob::energies_for(const Target& target) const {
  SynthesisSetup setup = make_setup();
  setup.object = &target.mesh;
  setup.geometry = target.geometry.get();
  std::vector<WeightedEnergy> out;
  for (std::size_t e = 0; e < energies_.size(); ++e)
    out.push_back({energies_[e].name, energies_[e].weight,
                   registry_->create<Energy>(nlohmann::json::parse(energy_blocks_[e]), energy_paths_[e])});
  prepare_energies(out, setup, where_, " (object " + target.mesh.name + ")");
  return out;
}

SynthesisJob::Measured SynthesisJob::measure(const Target& target, const Optimized& result) const {
  const Kinematics& kin = *kinematics_;
  const HandModel& hand = kin.model();
  const int m = static_cast<int>(fingers_.size());
  // The poses' count from the poses themselves (the result knows its own size).
  const std::int64_t B = static_cast<std::int64_t>(result.q.size()) / kin.q_size();
  const std::size_t E = energies_.size();
  const std::vector<double>& q = result.q;
  Measured out;

  // Final state: per-energy costs, contacts, metrics. The start's mean energy comes from the
  // optimizer on the CPU; a GPU run's is the whole batch's in float, so this object's is
  // evaluated here, like the end's. (The problem only reads the energies: const use.)
  // A GPU launch of several objects shared the job's energies, prepared with no object:
  // energies that read the object on the CPU (DexGraspNet's) need instances of its own.
  std::vector<WeightedEnergy> own;
  if (result.energies.empty() && make_setup().object != &target.mesh) own = energies_for(target);
  auto& energies = !own.empty() ? own
                                : const_cast<std::vector<WeightedEnergy>&>(result.energies.empty() ? energies_
                                                                                                   : result.energies);
  SynthesisProblem problem(kin, fingers_, *target.geometry, energies, B, target.surroundings.get());
  std::vector<double>& cost = out.cost;
  cost.assign(B, 0.0);
  out.energy_start = result.report.mean_cost.empty() ? 0.0 : result.report.mean_cost.front();
  if (use_cuda_) {
    problem.evaluate(result.q_init.data(), cost.data(), nullptr, nullptr);
    out.energy_start = mean_of(cost);
  }
  problem.evaluate(q.data(), cost.data(), nullptr, nullptr);
  const auto& queries = problem.contact_queries();
  const KinematicsState& state = problem.kinematics_state();
  out.points.assign(3 * m * B, 0.0);
  out.normals.assign(3 * m * B, 0.0);
  out.hand_points = state.contacts;
  for (std::int64_t i = 0; i < m * B; ++i)
    for (int c = 0; c < 3; ++c) {
      out.points[3 * i + c] = queries[i].closest[c];
      out.normals[3 * i + c] = queries[i].normal[c];
    }
  const Directions& metric_u = *metric_directions_;
  out.epsilon.assign(B, 0.0), out.epsilon_task.assign(B, 0.0), out.depth.assign(B, 0.0), out.touching.assign(B, 0.0);
  if (epsilon_support_) out.epsilon_support.assign(B, 0.0), out.epsilon_t_support.assign(B, 0.0);
  const int S = kin.sphere_count();
  std::vector<double> radii;
  for (const auto& s : hand.spheres) radii.push_back(s.radius);
  // Poses in parallel (a dataset's workers run one thread each and spread the objects).
  parallel_for(B, [&](std::int64_t b) {
    // Only fingers whose contact sphere is within the threshold of the surface push.
    std::vector<double> p, n;
    for (int i = 0; i < m; ++i) {
      const SurfacePoint& s = queries[m * b + i];
      if (s.distance - hand.fingers[fingers_[i]].radius > touch_threshold_) continue;
      p.insert(p.end(), s.closest, s.closest + 3);
      n.insert(n.end(), s.normal, s.normal + 3);
    }
    out.touching[b] = static_cast<double>(p.size() / 3);
    if (!p.empty()) {
      const GwsSamples g = estimate_gws(*exact_contact_, friction_, metric_u, p.data(), n.data(),
                                        static_cast<int>(p.size() / 3), normalize_);
      out.epsilon[b] = g.epsilon;
      out.epsilon_task[b] = (*task_epsilon_)(g.points.data());
      if (epsilon_support_) {
        const int touched = static_cast<int>(p.size() / 3);
        std::vector<double> normalized(p.size());
        apply_normalization(g.frame, p.data(), touched, normalized.data());
        out.epsilon_support[b] =
            support_epsilon(*exact_contact_, friction_, normalized.data(), n.data(), touched, metric_u, g.points.data())
                .value;
        // With the whole sphere as TWS, eps_t's walk is eps's (c = 1): not walked twice.
        out.epsilon_t_support[b] = tws_.gamma >= M_PI - 1e-12 ? out.epsilon_support[b]
                                                      : support_epsilon_t(*exact_contact_, friction_, normalized.data(),
                                                                          n.data(), touched, metric_u, g.points.data(), tws_)
                                                            .value;
      }
    }
    out.depth[b] = target.penetration->max_depth(&state.spheres[3 * S * b], radii.data(), S, nullptr);
  });

  // Pregrasp and squeeze: what a position-controlled hand is commanded to (squeeze.h).
  squeeze_poses(kin, fingers_, queries, q, B, squeeze_, out.pregrasp, out.squeeze);
  out.energy_table.assign(B * E, 0.0);
  for (std::size_t e = 0; e < E; ++e)
    for (std::int64_t b = 0; b < B; ++b) out.energy_table[b * E + e] = problem.energy_costs()[e * B + b];
  return out;
}

std::vector<PoseOutcome> SynthesisJob::simulate(const TriangleMesh& mesh, const std::vector<double>& grasp,
                                                const Measured& measured) const {
  if (!evaluator_) return {};
  const EvalScene scene{kinematics_->model(), mesh, tws_, friction_, articulation_};
  const auto B = static_cast<std::int64_t>(grasp.size()) / kinematics_->q_size();
  return evaluator_->evaluate(scene, {measured.pregrasp.data(), grasp.data(), measured.squeeze.data(), B});
}

nlohmann::json SynthesisJob::write_run(const Target& target, const Optimized& result,
                                       const nlohmann::json& cuda_timing, const std::string& dir,
                                       const JobContext& context) {
  const Kinematics& kin = *kinematics_;
  const HandModel& hand = kin.model();
  const int D = kin.q_size(), m = static_cast<int>(fingers_.size());
  const std::int64_t B = batch_;
  const std::size_t E = energies_.size();
  const std::vector<double>& q = result.q;
  const OptimizerReport& report = result.report;
  const double seconds = result.seconds;
  // With several objects on the GPU the optimization (its time, energy_per_iteration.npy)
  // is the whole batch's.
  const std::int64_t sharing = use_cuda_ ? static_cast<std::int64_t>(targets_.size()) : 1;
  const Measured measured = measure(target, result);
  const std::vector<double>& pregrasp = measured.pregrasp;
  const std::vector<double>& squeeze = measured.squeeze;
  const std::vector<double>& points = measured.points;
  const std::vector<double>& normals = measured.normals;
  const std::vector<double>& hand_points = measured.hand_points;
  const std::vector<double>& energy_table = measured.energy_table;
  const std::vector<double>& cost = measured.cost;
  const std::vector<double>& epsilon = measured.epsilon;
  const std::vector<double>& epsilon_task = measured.epsilon_task;
  const std::vector<double>& depth = measured.depth;
  const std::vector<double>& touching = measured.touching;
  const double energy_start = measured.energy_start;
  write_npy(dir + "/poses.npy", q, {B, D});
  write_npy(dir + "/initial_poses.npy", result.q_init, {B, D});
  write_npy(dir + "/pregrasp.npy", pregrasp, {B, D});
  write_npy(dir + "/squeeze.npy", squeeze, {B, D});
  write_npy(dir + "/contact_points.npy", points, {B, m, 3});
  write_npy(dir + "/contact_normals.npy", normals, {B, m, 3});
  write_npy(dir + "/hand_points.npy", hand_points, {B, m, 3});
  write_npy(dir + "/energies.npy", energy_table, {B, static_cast<std::int64_t>(E)});
  write_npy(dir + "/total_energy.npy", cost, {B});
  write_npy(dir + "/epsilon.npy", epsilon, {B});
  write_npy(dir + "/epsilon_t.npy", epsilon_task, {B});
  if (!measured.epsilon_support.empty()) {
    write_npy(dir + "/epsilon_support.npy", measured.epsilon_support, {B});
    write_npy(dir + "/epsilon_t_support.npy", measured.epsilon_t_support, {B});
  }
  write_npy(dir + "/penetration_depth.npy", depth, {B});
  write_npy(dir + "/energy_per_iteration.npy", report.mean_cost, {static_cast<std::int64_t>(report.mean_cost.size())});
  const auto R = static_cast<std::int64_t>(result.term_iterations.size());
  write_npy(dir + "/energy_terms.npy", result.term_means, {R, static_cast<std::int64_t>(E)});
  write_npy(dir + "/energy_terms_iterations.npy", result.term_iterations, {R});

  nlohmann::json summary;
  summary["name"] = name_;
  summary["pipeline"] = context.pipeline_path;
  summary["hand"] = hand.name;
  summary["object"] = target.mesh.name;
  summary["fingers"] = finger_names_;
  summary["batch"] = B;
  summary["seed"] = seed_;
  summary["settings"] = nlohmann::json::parse(settings_);
  summary["settings"]["object_index"] = target.index;  // a run of this object alone
  summary["q_layout"] = "translation(3), quaternion wxyz(4), joints in hand dof order";
  std::vector<std::string> dof_names;
  for (const auto& d : hand.dofs) dof_names.push_back(d.name);
  summary["joint_names"] = dof_names;
  summary["energies"] = nlohmann::json::array();
  for (std::size_t e = 0; e < E; ++e) {
    std::vector<double> column(B);
    for (std::int64_t b = 0; b < B; ++b) column[b] = energy_table[b * E + e];
    summary["energies"].push_back({{"type", energies_[e].name}, {"weight", energies_[e].weight}, {"mean", mean_of(column)}});
  }
  nlohmann::json stopped = nlohmann::json::object();
  for (int t = 0; t < kTerminationCount; ++t)
    stopped[termination_name(static_cast<Termination>(t))] = report.poses_by_termination[t];
  summary["optimizer"] = {{"termination", termination_name(report.termination)}, {"poses_by_termination", stopped},
                          {"iterations", report.iterations}, {"evaluations", report.evaluations},
                          {"calls", report.calls}, {"initial_cost", report.initial_cost()},
                          {"final_cost", report.final_cost()}, {"seconds", report.seconds},
                          {"message", report.message}, {"brief_report", report.brief_report()}};
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  summary["timing"] = {{"backend", use_cuda_ ? "cuda" : "cpu"},
                       {"synthesis_seconds", seconds}, {"per_pose_ms", 1e3 * seconds / std::max<std::int64_t>(B * sharing, 1)},
                       {"peak_memory_mb", usage.ru_maxrss / 1024.0}};
  if (!use_cuda_) summary["timing"]["synthesis_cpu_seconds"] = result.cpu_seconds;
  if (!cuda_timing.is_null()) summary["timing"]["cuda"] = cuda_timing;
  summary["timing"]["objects_in_batch"] = sharing;
  if (restarts_ > 0) summary["optimizer"]["restarted_per_round"] = result.restarted;
  summary["metrics"] = {{"epsilon_mean", mean_of(epsilon)}, {"epsilon_t_mean", mean_of(epsilon_task)},
                        {"penetration_mm_mean", 1e3 * mean_of(depth)},
                        {"penetration_mm_max", 1e3 * *std::max_element(depth.begin(), depth.end())},
                        {"fingers_touching_mean", mean_of(touching)},
                        {"energy_start", energy_start},
                        {"energy_end", mean_of(cost)}};
  summary["per_pose"] = {{"epsilon", epsilon}, {"epsilon_t", epsilon_task}, {"penetration_m", depth},
                         {"fingers_touching", touching}, {"total_energy", cost}};
  if (!measured.epsilon_support.empty()) {
    summary["metrics"]["epsilon_support_mean"] = mean_of(measured.epsilon_support);
    summary["per_pose"]["epsilon_support"] = measured.epsilon_support;
    summary["metrics"]["epsilon_t_support_mean"] = mean_of(measured.epsilon_t_support);
    summary["per_pose"]["epsilon_t_support"] = measured.epsilon_t_support;
  }
  write_file_atomic(dir + "/summary.json", summary.dump(1) + "\n");
  std::printf("%s: %lld poses of %s on %s in %.2f s (%lld evaluations, %s backend)\n", name_.c_str(),
              static_cast<long long>(B), hand.name.c_str(), target.mesh.name.c_str(), seconds,
              static_cast<long long>(report.evaluations), use_cuda_ ? "cuda" : "cpu");
  std::printf("  energy %.4g -> %.4g   epsilon %.3f   epsilon_t %.3f   penetration %.2f mm (max %.2f)   touching %.2f/%d\n",
              summary["metrics"]["energy_start"].get<double>(), mean_of(cost), mean_of(epsilon),
              mean_of(epsilon_task), 1e3 * mean_of(depth), summary["metrics"]["penetration_mm_max"].get<double>(),
              mean_of(touching), m);
  std::printf("  optimizer: %s\n", report.brief_report().c_str());
  return evaluator_ ? evaluate_target(target, dir, context.quiet) : summary["metrics"];
}

void SynthesisJob::evaluate_run(const std::string& dir, bool quiet) const {
  evaluate_target(targets_.front(), dir, quiet);
}

nlohmann::json SynthesisJob::evaluate_target(const Target& target, const std::string& dir, bool quiet) const {
  require(evaluator_ != nullptr, dir + ": no evaluator block to evaluate with");
  const HandModel& hand = kinematics_->model();
  const int D = hand.q_size();
  std::vector<std::int64_t> shape;
  const std::vector<double> grasp = read_npy(dir + "/poses.npy", &shape);
  require(shape.size() == 2 && shape[1] == D,
          dir + "/poses.npy: expected [B, " + std::to_string(D) + "] poses of " + hand.name);
  const std::vector<double> pregrasp = read_npy(dir + "/pregrasp.npy");
  const std::vector<double> squeeze = read_npy(dir + "/squeeze.npy");
  require(pregrasp.size() == grasp.size() && squeeze.size() == grasp.size(),
          dir + ": pregrasp.npy and squeeze.npy must have the shape of poses.npy");
  const std::int64_t B = shape[0];

  const EvalScene scene{hand, target.mesh, tws_, friction_, articulation_};
  if (!quiet) std::fprintf(stderr, "%s: evaluating %lld poses in simulation\n", name_.c_str(), static_cast<long long>(B));
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  const std::vector<PoseOutcome> out = evaluator_->evaluate(scene, {pregrasp.data(), grasp.data(), squeeze.data(), B});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_seconds = process_cpu_seconds() - cpu_start;

  std::vector<double> success(B), moved(B), turned(B), depth(B);
  std::vector<std::string> failure(B);
  nlohmann::json failures = nlohmann::json::object();
  std::int64_t held = 0;
  // The engine's own warnings, pose by pose, in the run folder (not the current folder).
  std::string log;
  for (std::int64_t b = 0; b < B; ++b)
    if (!out[b].log.empty()) log += "pose " + std::to_string(b) + ":\n" + out[b].log;
  if (!log.empty()) write_file_atomic(dir + "/simulation.log", log);
  else std::filesystem::remove(dir + "/simulation.log");
  for (std::int64_t b = 0; b < B; ++b) {
    success[b] = out[b].success ? 1 : 0;
    moved[b] = out[b].translation;
    turned[b] = out[b].rotation;
    depth[b] = out[b].penetration;
    failure[b] = out[b].failure;
    held += out[b].success;
    if (!out[b].success) failures[out[b].failure] = failures.value(out[b].failure, 0) + 1;
  }
  write_npy(dir + "/sim_success.npy", success, {B});
  write_npy(dir + "/sim_translation.npy", moved, {B});
  write_npy(dir + "/sim_rotation.npy", turned, {B});
  write_npy(dir + "/sim_penetration.npy", depth, {B});
  nlohmann::json summary = read_json_file(dir + "/summary.json");
  const double rate = B > 0 ? 100.0 * held / B : 0.0;
  summary["evaluation"] = {{"evaluator", nlohmann::json::parse(settings_).value("evaluator", nlohmann::json())},
                           {"success_rate", rate},
                           {"seconds", seconds},
                           {"per_pose_ms", 1e3 * seconds / std::max<std::int64_t>(B, 1)},
                           {"cpu_seconds", cpu_seconds},
                           {"cpu_per_pose_ms", 1e3 * cpu_seconds / std::max<std::int64_t>(B, 1)},
                           {"failures", failures}};
  summary["metrics"]["simulation_success"] = rate;
  summary["per_pose"]["sim_success"] = success;
  summary["per_pose"]["sim_failure"] = failure;
  write_file_atomic(dir + "/summary.json", summary.dump(1) + "\n");
  std::printf("  simulation success %.1f%% (%lld of %lld) in %.2f s", rate, static_cast<long long>(held),
              static_cast<long long>(B), seconds);
  // Failure classes with their counts: they add up to the failures.
  const char* separator = "; failed: ";
  for (const auto& f : failures.items()) {
    std::printf("%s%s x%d", separator, f.key().c_str(), f.value().get<int>());
    separator = ", ";
  }
  std::printf("\n");
  return summary["metrics"];
}

std::string SynthesisJob::export_scene(const std::string& dir, std::int64_t pose) const {
  require(evaluator_ != nullptr, dir + ": no evaluator block to export with");
  const HandModel& hand = kinematics_->model();
  std::vector<std::int64_t> shape;
  const std::vector<double> grasp = read_npy(dir + "/poses.npy", &shape);
  const std::vector<double> pregrasp = read_npy(dir + "/pregrasp.npy");
  const std::vector<double> squeeze = read_npy(dir + "/squeeze.npy");
  require(shape.size() == 2 && shape[1] == hand.q_size() && squeeze.size() == grasp.size() &&
              pregrasp.size() == grasp.size(),
          dir + "/poses.npy: expected [B, " + std::to_string(hand.q_size()) + "] poses of " + hand.name +
              ", with pregrasp.npy and squeeze.npy of the same shape");
  require(pose >= 0 && pose < shape[0],
          "pose " + std::to_string(pose) + " is out of range: the run has " + std::to_string(shape[0]) + " poses");
  const EvalScene scene{hand, targets_.front().mesh, tws_, friction_, articulation_};
  const std::size_t at = hand.q_size() * pose;
  return evaluator_->export_scene(scene, {&pregrasp[at], &grasp[at], &squeeze[at], 1});
}

}  // namespace dexwrench
