#include "dataset_job.h"

#include <omp.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cctype>
#include <cmath>
#include <ctime>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "dexwrench/object_source.h"
#include "dexwrench/parallel.h"
#include "dexwrench/pipeline.h"
#include "dexwrench/progress.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "npz.h"
#include "synthesis_job.h"
#include "workers.h"

namespace dexwrench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The dataset folder's marker: it holds the settings that make its objects what they are.
constexpr const char* kDatasetMarker = ".dexwrench-dataset";

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

bool is_synthesis_only(const std::string& key) { return key == "object_index" || key == "object_count"; }

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// "000042_torus_00042.npz": the index first, so files sort as the objects do.
std::string object_file(std::int64_t index, const std::string& name) {
  char prefix[24];
  std::snprintf(prefix, sizeof prefix, "%06lld_", static_cast<long long>(index));
  std::string file = prefix;
  for (char c : name) file += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return file + ".npz";
}

bool process_alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

// write_file_atomic's temporaries are NAME.tmp.PID.RANDOM: those of dead processes go.
void remove_stale_temporaries(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (const auto& item : fs::directory_iterator(dir, ec)) {
    const std::string name = item.path().filename().string();
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos) continue;
    const long pid = std::atol(name.c_str() + at + 5);
    if (!process_alive(pid) || pid == static_cast<long>(::getpid())) fs::remove(item.path(), ec);
  }
}

// Finished objects: the object files are the truth; a record comes from a manifest when one
// lists the file, else from the file itself (killed between the object's commit and the
// manifest's update).
std::map<std::int64_t, nlohmann::json> scan_finished(const std::string& output) {
  std::map<std::string, nlohmann::json> listed;  // file -> record
  const auto take = [&](const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return;
    const nlohmann::json m = read_json_file(path);
    for (const auto& r : m.value("objects", nlohmann::json::array())) {
      const std::string file = r.at("file").get<std::string>();
      listed[file] = r;
    }
  };
  take(output + "/manifest.json");
  std::error_code ec;
  if (fs::is_directory(output + "/parts", ec))
    for (const auto& item : fs::directory_iterator(output + "/parts", ec))
      if (item.path().extension() == ".json") take(item.path().string());
  std::map<std::int64_t, nlohmann::json> finished;
  for (const auto& item : fs::directory_iterator(output + "/objects", ec)) {
    const std::string file = item.path().filename().string();
    if (item.path().extension() != ".npz" || file.find(".tmp.") != std::string::npos) continue;
    nlohmann::json record;
    if (listed.count(file)) {
      record = listed[file];
    } else {
      const auto members = dataset::read_npz_members(item.path().string());
      require(members.count("record.json") == 1, item.path().string() + ": no record.json (not a dataset object file)");
      record = nlohmann::json::parse(members.at("record.json"));
    }
    const std::int64_t index = record.at("index").get<std::int64_t>();
    finished[index] = std::move(record);
  }
  return finished;
}

// CPU time of this thread: a simulation's cost apart from what else the machine runs.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU time of this thread and its OpenMP team: the synthesis' threads (the commit stage's
// run beside them and are not counted). All of the synthesis when OMP_NUM_THREADS=1; with more,
// the team's threads are those the runtime keeps between parallel regions.
double team_cpu_seconds() {
  double total = 0;
#pragma omp parallel reduction(+ : total)
  total += thread_cpu_seconds();
  return total;
}

double host_peak_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

// One batch between synthesis and commit.
struct Batch {
  std::vector<SynthesisJob::Target> targets;
  std::vector<SynthesisJob::Optimized> results;
  std::vector<std::uint64_t> seeds;
  double synthesis_seconds = 0;  // query structures + optimization
  double optimize_seconds = 0;   // the optimization alone
  double synthesis_cpu_seconds = 0;  // CPU time of the synthesis' threads (team_cpu_seconds)
};

}  // namespace

std::vector<ConfigKey> DatasetJob::keys() {
  std::vector<ConfigKey> keys;
  for (ConfigKey key : synthesis_keys()) {
    if (is_synthesis_only(key.name)) continue;
    if (key.name == "batch") key.default_value = std::int64_t{20}, key.doc = "grasps per object";
    if (key.name == "backend") key.default_value = std::string("auto");
    if (key.name == "output")
      key.default_value = std::string("results/dataset"),
      key.doc = "dataset folder: objects/NAME.npz, manifest.json, summary.json (resumed, never replaced)";
    if (key.name == "object") key.doc = "the object set: object.procedural (count: thousands) or object.set";
    keys.push_back(std::move(key));
  }
  keys.push_back(int_key("objects_per_batch", 50, 1, 100000, "objects synthesized together (one GPU launch)"));
  keys.push_back(int_key("threads", 0, 0, 4096,
                         "threads that measure, simulate (one MuJoCo data each) and write finished batches "
                         "while the next synthesizes; 0: this host's cores over the processes on it"));
  keys.push_back(string_key("shard", "0/1", {}, "I/N: this process makes the objects whose index % N == I "
                                                "(for schedulers without MPI; the CLI's --shard)"));
  keys.push_back(bool_key("resume", true,
                          "go on from the objects already in `output` (false: remove them and start over)"));
  keys.push_back(string_key("title", "", {}, "heading of the printed summary"));
  keys.push_back(string_key("method", "ours", {}, "this pipeline's row label in the printed summary"));
  keys.push_back(json_key("paper", "[{method, ss, mp_mm, epsilon, time}]: published figures printed beside ours"));
  return keys;
}

DatasetJob::DatasetJob(const Registry&, const Config& config)
    : name_(config.string("name")), title_(config.string("title")), method_(config.string("method")), output_(config.string("output")),
      per_batch_(config.integer("objects_per_batch")), threads_(config.integer("threads")),
      resume_(config.boolean("resume")), seed_(static_cast<std::uint64_t>(config.integer("seed"))) {
  // The synthesis pipeline inside: every key of job.synthesis, as the config holds it.
  nlohmann::json s = nlohmann::json::object();
  for (const ConfigKey& key : synthesis_keys()) {
    if (is_synthesis_only(key.name)) continue;
    switch (key.type) {
      case KeyType::kBool: s[key.name] = config.boolean(key.name); break;
      case KeyType::kInt: s[key.name] = config.integer(key.name); break;
      case KeyType::kNumber: s[key.name] = config.number(key.name); break;
      case KeyType::kString: s[key.name] = config.string(key.name); break;
      case KeyType::kNumbers: s[key.name] = config.numbers(key.name); break;
      default:
        if (!config.json(key.name).is_null()) s[key.name] = config.json(key.name);
    }
  }
  // Poses of one object run on one thread: the pool spreads the objects.
  if (s.contains("evaluator") && s["evaluator"].is_object() && !s["evaluator"].contains("threads"))
    s["evaluator"]["threads"] = 1;
  synthesis_ = s.dump();
  nlohmann::json identity = s;
  for (const char* key : {"name", "comment", "output", "backend"}) identity.erase(key);
  // Settings that change the time, not the results.
  if (identity.contains("evaluator") && identity["evaluator"].is_object())
    for (const char* key : {"threads", "cull"}) identity["evaluator"].erase(key);
  identity["format"] = "dexwrench dataset 1";
  identity_ = identity.dump(1) + "\n";

  const std::string& shard = config.string("shard");
  int i = -1, n = -1;
  char tail = 0;
  require(std::sscanf(shard.c_str(), "%d/%d%c", &i, &n, &tail) == 2 && n >= 1 && i >= 0 && i < n,
          config.where("shard") + ": expected I/N with 0 <= I < N (e.g. \"0/4\"), got \"" + shard + "\"");
  shard_ = i, shards_ = n;
  if (!config.json("paper").is_null()) {
    require(config.json("paper").is_array(), config.where("paper") + ": expected [{method, ss, mp_mm, epsilon, time}]");
    paper_ = config.json("paper").dump();
  }
}

int DatasetJob::run(const JobContext& context) {
  std::unique_ptr<dataset::Workers> workers = dataset::start_workers(context.pipeline_path);
  try {
    return run_with(context, *workers);
  } catch (const std::exception& e) {
    if (workers->size() > 1) {
      // One rank's error ends all of them (the others would wait at the next barrier).
      std::fprintf(stderr, "error (rank %d): %s\n", workers->rank(), e.what());
      workers->abort_all();
    }
    throw;
  }
}

int DatasetJob::run_with(const JobContext& context, dataset::Workers& workers_ref) {
  const std::string where = context.pipeline_path;
  const auto start = Clock::now();
  dataset::Workers* workers = &workers_ref;
  const int rank = workers->rank(), ranks = workers->size();
  const bool lead = rank == 0;
  const bool quiet = context.quiet || !lead;
  nlohmann::json s = nlohmann::json::parse(synthesis_);
  const std::string objects_dir = output_ + "/objects";

  // The output: a dataset folder of these settings, or a new one. Only rank 0 writes here.
  if (lead) {
    std::error_code ec;
    require(!fs::exists(output_, ec) || fs::is_directory(output_, ec),
            where + ": output: " + output_ + " exists and is not a folder");
    const std::string marker = output_ + "/" + kDatasetMarker;
    if (fs::exists(marker, ec)) {
      const std::string earlier = read_text(marker);
      if (earlier != identity_ && resume_) {
        // Name the keys that differ, so that the user sees what changed.
        std::string keys;
        const nlohmann::json now = nlohmann::json::parse(identity_);
        const nlohmann::json then = nlohmann::json::parse(earlier, nullptr, false);
        for (const auto& item : now.items())
          if (!then.is_object() || !then.contains(item.key()) || then[item.key()] != item.value())
            keys += (keys.empty() ? "" : ", ") + item.key();
        if (then.is_object())
          for (const auto& item : then.items())
            if (!now.contains(item.key())) keys += (keys.empty() ? "" : ", ") + item.key();
        throw Error(where + ": output: " + output_ + " holds a dataset made with other settings (" +
                    (keys.empty() ? std::string("see ") + marker : "they differ in: " + keys) +
                    "); choose another output, or --set resume=false to remove its objects and start over");
      }
      if (!resume_) {
        fs::remove_all(objects_dir, ec);
        fs::remove_all(output_ + "/parts", ec);
        fs::remove(output_ + "/manifest.json", ec);
        fs::remove(output_ + "/summary.json", ec);
      }
    } else {
      require(!fs::exists(output_, ec) || fs::is_empty(output_, ec),
              where + ": output: " + output_ + " exists and is not a dexwrench dataset folder (no " + kDatasetMarker +
                  "), so nothing is written there; choose another output");
    }
    make_dirs(objects_dir);
    write_file_atomic(marker, identity_);
    remove_stale_temporaries(objects_dir);
    remove_stale_temporaries(output_);
    remove_stale_temporaries(output_ + "/parts");
  }
  workers->barrier();
  // Every process sees the same finished set before any writes (so all deal the same list).
  const std::map<std::int64_t, nlohmann::json> finished = scan_finished(output_);
  workers->barrier();

  const auto source = context.registry.create<ObjectSource>(s["object"], where + ": object");
  const std::int64_t count = source->count();
  std::vector<std::int64_t> pending;
  std::int64_t in_shard = 0, done_before = 0;
  for (std::int64_t i = 0; i < count; ++i) {
    if (i % shards_ != shard_) continue;
    ++in_shard;
    if (finished.count(i)) ++done_before;
    else pending.push_back(i);
  }
  const std::int64_t units = (static_cast<std::int64_t>(pending.size()) + per_batch_ - 1) / per_batch_;

  // One GPU per process: the rank modulo the devices present.
  const std::string backend = s["backend"].get<std::string>();
  const int gpus = cuda_device_count();
  if (backend != "cpu" && gpus > 0) cuda_use_device(rank % gpus);
  SynthesisJob job(context.registry, Config::parse(s, synthesis_keys(), where, {}), /*load_objects=*/false);
  job.prepare(where);
  const int threads = static_cast<int>(
      threads_ > 0 ? threads_
                   : std::max(1u, std::thread::hardware_concurrency() / static_cast<unsigned>(workers->local_size())));
  const std::int64_t B = job.batch();
  const int D = job.kinematics().q_size(), m = static_cast<int>(job.finger_names().size());
  const auto E = static_cast<std::int64_t>(job.energies().size());
  nlohmann::json energy_names = nlohmann::json::array();
  for (const auto& e : job.energies()) energy_names.push_back(e.name);
  std::vector<std::string> joint_names;
  for (const auto& d : job.kinematics().model().dofs) joint_names.push_back(d.name);

  if (lead && !context.quiet)
    std::fprintf(stderr, "%s: %lld objects x %lld grasps (%lld done earlier), %s, %s backend, %d threads each%s\n",
                 name_.c_str(), static_cast<long long>(in_shard), static_cast<long long>(B),
                 static_cast<long long>(done_before), workers->description().c_str(), job.uses_cuda() ? "cuda" : "cpu",
                 threads, shards_ > 1 ? (", shard " + std::to_string(shard_) + "/" + std::to_string(shards_)).c_str() : "");

  // This process's records (a manifest part when several processes write), and its figures.
  const bool alone = ranks == 1 && shards_ == 1;
  const std::string part = output_ + "/parts/shard" + std::to_string(shard_) + "of" + std::to_string(shards_) +
                           "-rank" + std::to_string(rank) + "-pid" + std::to_string(::getpid()) + ".json";
  std::map<std::int64_t, nlohmann::json> records = alone ? finished : std::map<std::int64_t, nlohmann::json>{};
  std::int64_t objects_done = 0, grasps_done = 0;
  double synthesis_seconds = 0, synthesis_cpu_seconds = 0, optimize_seconds = 0, commit_seconds = 0, simulate_seconds = 0, simulate_cpu = 0;
  std::mutex progress_mutex;
  Progress progress(name_ + (ranks > 1 ? " (batches, all ranks)" : ""), ranks > 1 ? units : in_shard, quiet,
                    ranks > 1 ? 0 : done_before);
  std::int64_t dealt_shown = 0;

  // Measures, simulates and writes one object; returns its record.
  const auto commit_object = [&](const SynthesisJob::Target& target, const SynthesisJob::Optimized& result,
                                 std::uint64_t seed, double batch_share, double batch_cpu_share) {
    const auto t0 = Clock::now();
    const SynthesisJob::Measured measured = job.measure(target, result);
    const double measure_seconds = seconds_since(t0);
    const auto t1 = Clock::now();
    const double cpu0 = thread_cpu_seconds();
    const std::vector<PoseOutcome> outcomes = job.simulate(target.mesh, result.q, measured);
    const double simulate_seconds = seconds_since(t1), simulate_cpu = thread_cpu_seconds() - cpu0;
    dataset::NpzWriter npz;
    npz.add("grasp", result.q, {B, D});
    npz.add("pregrasp", measured.pregrasp, {B, D});
    npz.add("squeeze", measured.squeeze, {B, D});
    npz.add("initial", result.q_init, {B, D});
    npz.add("contact_points", measured.points, {B, m, 3});
    npz.add("contact_normals", measured.normals, {B, m, 3});
    npz.add("hand_points", measured.hand_points, {B, m, 3});
    npz.add("energies", measured.energy_table, {B, E});
    npz.add("total_energy", measured.cost, {B});
    npz.add("epsilon", measured.epsilon, {B});
    npz.add("epsilon_t", measured.epsilon_task, {B});
    if (!measured.epsilon_support.empty()) {
      npz.add("epsilon_support", measured.epsilon_support, {B});
      npz.add("epsilon_t_support", measured.epsilon_t_support, {B});
    }
    npz.add("penetration", measured.depth, {B});
    npz.add("fingers_touching", measured.touching, {B});
    npz.add("object_vertices", target.mesh.vertices, {target.mesh.vertex_count(), 3});
    npz.add("object_triangles", target.mesh.triangles, {target.mesh.triangle_count(), 3});
    double penetration = 0, worst = 0, epsilon = 0;
    std::int64_t positive = 0, held = 0;
    for (std::int64_t b = 0; b < B; ++b) {
      penetration += 1e3 * measured.depth[b], worst = std::max(worst, 1e3 * measured.depth[b]);
      epsilon += measured.epsilon[b], positive += measured.epsilon[b] > 0;
    }
    nlohmann::json failures = nlohmann::json::object();
    if (!outcomes.empty()) {
      std::vector<double> success(B), moved(B), turned(B), depth(B);
      std::vector<std::string> failure(B);
      for (std::int64_t b = 0; b < B; ++b) {
        success[b] = outcomes[b].success, moved[b] = outcomes[b].translation, turned[b] = outcomes[b].rotation;
        depth[b] = outcomes[b].penetration, failure[b] = outcomes[b].failure;
        held += outcomes[b].success;
        if (!outcomes[b].success) failures[outcomes[b].failure] = failures.value(outcomes[b].failure, 0) + 1;
      }
      npz.add("sim_success", success, {B});
      npz.add("sim_translation", moved, {B});
      npz.add("sim_rotation", turned, {B});
      npz.add("sim_penetration", depth, {B});
      npz.add_strings("sim_failure", failure);
    }
    const std::string file = object_file(target.index, target.mesh.name);
    nlohmann::json record = {{"index", target.index}, {"object", target.mesh.name}, {"file", file},
                             {"seed", seed}, {"grasps", B}, {"penetration_mm_sum", penetration},
                             {"penetration_mm_max", worst}, {"epsilon_sum", epsilon}, {"epsilon_positive", positive},
                             {"backend", job.uses_cuda() ? "cuda" : "cpu"}, {"rank", rank},
                             {"synthesis_seconds_share", batch_share}, {"synthesis_cpu_seconds_share", batch_cpu_share},
                             {"measure_seconds", measure_seconds},
                             {"simulate_seconds", simulate_seconds}, {"simulate_cpu_seconds", simulate_cpu}};
    if (!outcomes.empty()) record["simulated"] = true, record["held"] = held, record["failures"] = failures;
    if (!measured.epsilon_support.empty()) {
      double sum = 0;
      for (const double e : measured.epsilon_support) sum += e;
      record["epsilon_support_sum"] = sum;
      sum = 0;
      for (const double e : measured.epsilon_t_support) sum += e;
      record["epsilon_t_support_sum"] = sum;
    }
    nlohmann::json about = record;
    about["q_layout"] = "translation(3), quaternion wxyz(4), joints in joint_names order";
    about["joint_names"] = joint_names;
    about["fingers"] = job.finger_names();
    about["energy_names"] = energy_names;
    about["hand"] = job.kinematics().model().name;
    npz.add_raw("record.json", about.dump(1) + "\n");
    write_file_atomic(objects_dir + "/" + file, npz.bytes());  // the object's commit
    record["commit_seconds"] = seconds_since(t0);
    return record;
  };

  // Writes this process's manifest: all of it when alone, else its part.
  const auto write_manifest = [&]() {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& [index, record] : records) list.push_back(record);
    write_file_atomic(alone ? output_ + "/manifest.json" : part,
                      nlohmann::json{{"name", name_}, {"objects", list}}.dump(1) + "\n");
  };

  // The commit stage: a thread that takes finished batches and spreads their objects
  // over `threads` workers, while the main thread synthesizes the next batch.
  std::mutex slot_mutex;
  std::condition_variable slot_changed;
  std::optional<Batch> slot;
  bool no_more = false;
  std::exception_ptr failure;
  std::thread committer([&] {
    try {
      for (;;) {
        Batch batch;
        {
          std::unique_lock<std::mutex> lock(slot_mutex);
          slot_changed.wait(lock, [&] { return slot.has_value() || no_more; });
          if (!slot) return;
          batch = std::move(*slot);
          slot.reset();
        }
        slot_changed.notify_all();
        const auto t0 = Clock::now();
        const std::size_t n = batch.targets.size();
        std::vector<nlohmann::json> out(n);
        std::atomic<std::size_t> next{0};
        std::exception_ptr worker_failure;
        std::mutex failure_mutex;
        std::vector<std::thread> pool;
        for (int w = 0; w < std::min<int>(threads, static_cast<int>(n)); ++w)
          pool.emplace_back([&] {
            omp_set_num_threads(1);  // the pool is the parallelism
            try {
              for (std::size_t t = next++; t < n; t = next++) {
                out[t] = commit_object(batch.targets[t], batch.results[t], batch.seeds[t],
                                       batch.synthesis_seconds / static_cast<double>(n),
                                       batch.synthesis_cpu_seconds / static_cast<double>(n));
                std::lock_guard<std::mutex> lock(progress_mutex);
                if (ranks == 1) progress.advance(1);
              }
            } catch (...) {
              std::lock_guard<std::mutex> lock(failure_mutex);
              if (!worker_failure) worker_failure = std::current_exception();
              next = n;
            }
          });
        for (std::thread& t : pool) t.join();
        if (worker_failure) std::rethrow_exception(worker_failure);
        std::lock_guard<std::mutex> lock(progress_mutex);
        for (nlohmann::json& record : out) {
          ++objects_done, grasps_done += B;
          simulate_seconds += record["simulate_seconds"].get<double>();
          simulate_cpu += record["simulate_cpu_seconds"].get<double>();
          const std::int64_t index = record["index"].get<std::int64_t>();
          records[index] = std::move(record);
        }
        write_manifest();
        commit_seconds += seconds_since(t0);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(slot_mutex);
      failure = std::current_exception();
      no_more = true;
      slot_changed.notify_all();
    }
  });
  const auto stop_committer = [&] {
    {
      std::lock_guard<std::mutex> lock(slot_mutex);
      no_more = true;
    }
    slot_changed.notify_all();
    committer.join();
  };

  double gpu_peak_mb = 0;
  nlohmann::json last_launch;  // the last batch's GPU figures (stage times, restart rounds)
  try {
    const JobContext inner{context.registry, context.pipeline_path, context.base_dir, true};
    for (std::int64_t unit = workers->next(units); unit >= 0; unit = workers->next(units)) {
      if (ranks > 1 && lead) {
        progress.advance(unit + 1 - dealt_shown);
        dealt_shown = unit + 1;
      }
      const auto t0 = Clock::now();
      const double cpu0 = team_cpu_seconds();
      const std::int64_t begin = unit * per_batch_;
      const std::int64_t end = std::min<std::int64_t>(begin + per_batch_, static_cast<std::int64_t>(pending.size()));
      Batch batch;
      batch.targets.resize(end - begin);
      // Query structures of the batch's objects, in parallel (the builders are const).
      parallel_for(end - begin, [&](std::int64_t k) {
        batch.targets[k] = job.make_target(pending[begin + k], source->mesh(pending[begin + k]));
      });
      // A seed per object: its grasps do not depend on the batch, the rank or the shard.
      for (std::int64_t k = begin; k < end; ++k) batch.seeds.push_back(mix_seed(seed_, static_cast<std::uint64_t>(pending[k])));
      nlohmann::json cuda_timing;
      const auto t1 = Clock::now();
      batch.results = job.optimize(batch.targets, batch.seeds, inner, cuda_timing);
      batch.optimize_seconds = seconds_since(t1);
      optimize_seconds += batch.optimize_seconds;
      if (cuda_timing.is_object()) {
        gpu_peak_mb = std::max(gpu_peak_mb, cuda_timing.value("gpu_memory_mb", 0.0));
        last_launch = cuda_timing;
      }
      batch.synthesis_seconds = seconds_since(t0);
      batch.synthesis_cpu_seconds = team_cpu_seconds() - cpu0;
      synthesis_seconds += batch.synthesis_seconds;
      synthesis_cpu_seconds += batch.synthesis_cpu_seconds;
      std::unique_lock<std::mutex> lock(slot_mutex);
      slot_changed.wait(lock, [&] { return !slot.has_value() || no_more; });
      if (failure) break;
      slot = std::move(batch);
      lock.unlock();
      slot_changed.notify_all();
    }
  } catch (...) {
    stop_committer();
    throw;
  }
  stop_committer();
  if (failure) std::rethrow_exception(failure);
  progress.finish();
  const double wall = seconds_since(start);

  // The figures of every process, merged by rank 0 with the dataset on disk.
  const nlohmann::json mine = {{"rank", rank}, {"objects", objects_done}, {"grasps", grasps_done},
                               {"synthesis_seconds", synthesis_seconds}, {"synthesis_cpu_seconds", synthesis_cpu_seconds},
                               {"optimize_seconds", optimize_seconds},
                               {"commit_seconds", commit_seconds}, {"simulate_thread_seconds", simulate_seconds},
                               {"simulate_cpu_seconds", simulate_cpu},
                               {"wall_seconds", wall}, {"host_peak_mb", host_peak_mb()},
                               {"gpu_peak_mb", gpu_peak_mb}, {"threads", threads},
                               {"device", job.uses_cuda() ? cuda_device_description() : std::string("cpu")},
                               {"last_launch", last_launch}};
  const std::vector<std::string> all = workers->gather(mine.dump());
  workers->barrier();  // every rank's objects are on disk
  if (!lead) return 0;

  const std::map<std::int64_t, nlohmann::json> dataset = scan_finished(output_);
  nlohmann::json list = nlohmann::json::array();
  std::int64_t grasps = 0, held = 0, simulated = 0, positive = 0, support_grasps = 0, support_t_grasps = 0;
  double penetration = 0, epsilon = 0, synthesis_cpu = 0, epsilon_support = 0, epsilon_t_support = 0;
  nlohmann::json failures = nlohmann::json::object();
  for (const auto& [index, r] : dataset) {
    list.push_back(r);
    synthesis_cpu += r.value("synthesis_cpu_seconds_share", 0.0);
    grasps += r["grasps"].get<std::int64_t>();
    penetration += r["penetration_mm_sum"].get<double>(), epsilon += r["epsilon_sum"].get<double>();
    positive += r["epsilon_positive"].get<std::int64_t>();
    if (r.contains("epsilon_support_sum"))
      epsilon_support += r["epsilon_support_sum"].get<double>(), support_grasps += r["grasps"].get<std::int64_t>();
    if (r.contains("epsilon_t_support_sum"))  // objects made before it existed have none
      epsilon_t_support += r["epsilon_t_support_sum"].get<double>(), support_t_grasps += r["grasps"].get<std::int64_t>();
    if (r.value("simulated", false)) {
      simulated += r["grasps"].get<std::int64_t>(), held += r["held"].get<std::int64_t>();
      for (const auto& f : r["failures"].items()) failures[f.key()] = failures.value(f.key(), 0) + f.value().get<int>();
    }
  }
  write_file_atomic(output_ + "/manifest.json", nlohmann::json{{"name", name_}, {"objects", list}}.dump(1) + "\n");
  // Parts now in the manifest: this run's and those of processes that are gone.
  std::error_code ec;
  if (fs::is_directory(output_ + "/parts", ec))
    for (const auto& item : fs::directory_iterator(output_ + "/parts", ec)) {
      const std::string name = item.path().filename().string();
      const std::size_t at = name.rfind("-pid");
      const long pid = at == std::string::npos ? 0 : std::atol(name.c_str() + at + 4);
      if (ranks > 1 || pid == static_cast<long>(::getpid()) || !process_alive(pid)) fs::remove(item.path(), ec);
    }

  nlohmann::json processes = nlohmann::json::array();
  std::int64_t run_grasps = 0;
  double run_synthesis = 0, run_optimize = 0, run_commit = 0, run_simulate = 0, run_simulate_cpu = 0, host_peak = 0,
         gpu_peak = 0;
  for (const std::string& text : all) {
    const nlohmann::json p = nlohmann::json::parse(text);
    run_grasps += p["grasps"].get<std::int64_t>();
    run_synthesis = std::max(run_synthesis, p["synthesis_seconds"].get<double>());
    run_optimize = std::max(run_optimize, p["optimize_seconds"].get<double>());
    run_commit = std::max(run_commit, p["commit_seconds"].get<double>());
    run_simulate += p["simulate_thread_seconds"].get<double>();
    run_simulate_cpu += p["simulate_cpu_seconds"].get<double>();
    host_peak = std::max(host_peak, p["host_peak_mb"].get<double>());
    gpu_peak = std::max(gpu_peak, p["gpu_peak_mb"].get<double>());
    processes.push_back(p);
  }
  const double ss = simulated > 0 ? 100.0 * held / simulated : NAN;
  const double mp = grasps > 0 ? penetration / grasps : NAN, eps = grasps > 0 ? epsilon / grasps : NAN;
  nlohmann::json summary = {
      {"name", name_}, {"title", title_}, {"pipeline", context.pipeline_path},
      {"complete", static_cast<std::int64_t>(dataset.size()) == count}, {"objects", dataset.size()},
      {"objects_in_set", count}, {"grasps", grasps}, {"grasps_per_object", B},
      {"ss_percent", std::isfinite(ss) ? nlohmann::json(ss) : nlohmann::json()},
      {"mp_mm", mp}, {"epsilon_mean", eps}, {"epsilon_positive", positive},
      {"valid_grasps", held}, {"simulated_grasps", simulated}, {"failures", failures},
      // Over the objects on disk (each object's share of its unit's synthesis CPU time).
      {"synthesis_cpu_seconds", synthesis_cpu},
      {"synthesis_cpu_seconds_per_valid_grasp", held > 0 ? nlohmann::json(synthesis_cpu / held) : nlohmann::json()},
      {"this_run",
       {{"processes", processes}, {"ranks", ranks}, {"shard", std::to_string(shard_) + "/" + std::to_string(shards_)},
        {"grasps", run_grasps}, {"wall_seconds", wall},
        {"grasps_per_second", wall > 0 ? run_grasps / wall : 0.0},
        {"synthesis_poses_per_second", run_synthesis > 0 ? run_grasps / run_synthesis : 0.0},
        // The optimization alone (no query structures, no metrics): the GPU's share.
        {"optimize_poses_per_second", run_optimize > 0 ? run_grasps / run_optimize : 0.0},
        // The commit stage: metrics, simulation and writing, on `threads` threads per process.
        {"commit_grasps_per_second", run_commit > 0 ? run_grasps / run_commit : 0.0},
        {"simulate_seconds_per_grasp_per_thread", run_grasps > 0 ? run_simulate / run_grasps : 0.0},
        // CPU time of MuJoCo a grasp: cores / this = the rate a host of that many free cores reaches.
        {"simulate_cpu_seconds_per_grasp", run_grasps > 0 ? run_simulate_cpu / run_grasps : 0.0},
        {"host_peak_mb", host_peak}, {"gpu_peak_mb", gpu_peak}}}};
  // Over the objects made with gws.epsilon_support (all of them unless the key changed between runs).
  if (support_grasps > 0) summary["epsilon_support_mean"] = epsilon_support / support_grasps;
  if (support_t_grasps > 0) summary["epsilon_t_support_mean"] = epsilon_t_support / support_t_grasps;
  if (!paper_.empty()) summary["paper"] = nlohmann::json::parse(paper_);
  write_file_atomic(output_ + "/summary.json", summary.dump(1) + "\n");
  if (shards_ > 1)
    write_file_atomic(output_ + "/summary-shard" + std::to_string(shard_) + "of" + std::to_string(shards_) + ".json",
                      summary.dump(1) + "\n");

  // The summary beside the published figures.
  const auto cell = [](double x, const char* format) {
    if (!std::isfinite(x)) return std::string("-");
    char b[32];
    std::snprintf(b, sizeof b, format, x);
    return std::string(b);
  };
  std::printf("%s\n", (title_.empty() ? name_ : title_).c_str());
  std::printf("| method | grasps | objects | SS (%%) | MP (mm) | eps | valid | synthesis CPU s / valid | time |\n"
              "|---|---|---|---|---|---|---|---|---|\n");
  std::printf("| %s (this build) | %lld | %zu | %s | %s | %s | %lld | %s | %s s this run (%lld grasps, %.1f grasps/s) |\n",
              method_.c_str(), static_cast<long long>(grasps), dataset.size(), cell(ss, "%.1f").c_str(),
              cell(mp, "%.2f").c_str(), cell(eps, "%.3f").c_str(), static_cast<long long>(held),
              cell(held > 0 ? synthesis_cpu / held : NAN, "%.2f").c_str(), cell(wall, "%.1f").c_str(),
              static_cast<long long>(run_grasps), wall > 0 ? run_grasps / wall : 0.0);
  if (!paper_.empty())
    for (const auto& row : nlohmann::json::parse(paper_)) {
      const auto num = [&](const char* key, const char* format) {
        return row.contains(key) && row[key].is_number() ? cell(row[key].get<double>(), format) : std::string("-");
      };
      std::printf("| %s (paper) | %s | %s | %s | %s | %s | - | - | %s |\n", row.value("method", std::string("?")).c_str(),
                  num("grasps", "%.0f").c_str(), num("objects", "%.0f").c_str(), num("ss", "%.1f").c_str(),
                  num("mp_mm", "%.1f").c_str(), num("epsilon", "%.2f").c_str(),
                  row.value("time", std::string("-")).c_str());
    }
  std::printf("synthesis %.1f s (%.0f poses/s; optimization alone %.0f poses/s), measure + simulate + write %.1f s "
              "(%.1f grasps/s; simulation %.2f s a grasp on one thread, %.2f s of CPU); host memory peak %.0f MB, GPU %.0f MB; %s%s\n",
              run_synthesis, run_synthesis > 0 ? run_grasps / run_synthesis : 0.0,
              run_optimize > 0 ? run_grasps / run_optimize : 0.0, run_commit,
              run_commit > 0 ? run_grasps / run_commit : 0.0, run_grasps > 0 ? run_simulate / run_grasps : 0.0,
              run_grasps > 0 ? run_simulate_cpu / run_grasps : 0.0, host_peak, gpu_peak, output_.c_str(),
              static_cast<std::int64_t>(dataset.size()) == count ? "" : " (not complete: run the same command again)");
  if (support_grasps > 0)
    std::printf("eps above is the paper's estimate (the smallest sampled |w|); Eq. 3's epsilon by the support "
                "function (gws.epsilon_support) is %.3f over %lld grasps, its epsilon_t %.3f\n",
                epsilon_support / support_grasps, static_cast<long long>(support_grasps),
                support_t_grasps > 0 ? epsilon_t_support / support_t_grasps : 0.0);
  if (failures.size()) {
    std::printf("failed grasps by class:");
    for (const auto& f : failures.items()) std::printf(" %s x%d", f.key().c_str(), f.value().get<int>());
    std::printf("\n");
  }
  return 0;
}

}  // namespace dexwrench
