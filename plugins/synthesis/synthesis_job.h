// job.synthesis: task-oriented hand pose synthesis end to end (paper Sec. IV-B, IV-C).
//
// Composes a hand, an object, its geometry queries, a task (TWS, fingers, friction,
// initialization), a contact model, weighted energies and an optimizer; synthesizes
// a batch of poses; measures them (epsilon, epsilon_t, penetration depth, energies);
// and writes the run folder atomically. With object_count > 1 the batch holds `batch`
// poses on each of several objects (one launch on the GPU), and the output folder holds
// one run folder per object.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/contact_model.h"
#include "dexwrench/evaluator.h"
#include "dexwrench/geometry.h"
#include "dexwrench/hand.h"
#include "dexwrench/job.h"
#include "dexwrench/kinematics.h"
#include "dexwrench/mesh.h"
#include "dexwrench/optimizer.h"
#include "dexwrench/penetration.h"
#include "dexwrench/task.h"
#include "initialization.h"
#include "squeeze.h"
#include "synthesis_problem.h"

namespace dexwrench {

class Registry;

// The keys of job.synthesis (register.cc), also used to rebuild a run from its summary.
std::vector<ConfigKey> synthesis_keys();

class SynthesisJob final : public Job {
 public:
  SynthesisJob(const Registry& registry, const Config& config) : SynthesisJob(registry, config, true) {}
  // `load_objects` false: the object block is not read; a driver of many batches
  // (job.dataset) brings its objects through make_target / optimize.
  SynthesisJob(const Registry& registry, const Config& config, bool load_objects);
  int run(const JobContext& context) override;
  // Simulates the poses of a run folder made by this job: writes sim_*.npy and adds the
  // results to its summary.json (each file replaced atomically).
  void evaluate_run(const std::string& dir, bool quiet) const;
  // The evaluator's scene (MJCF) of pose `pose` of a run folder.
  std::string export_scene(const std::string& dir, std::int64_t pose) const;

  // One object of a batch, with its query structures.
  struct Target {
    std::int64_t index = 0;  // in the object block's meshes
    TriangleMesh mesh;
    std::unique_ptr<ObjectGeometry> geometry;      // contact queries (the moving part)
    std::unique_ptr<ObjectGeometry> surroundings;  // sphere distances, when fixed parts exist
    std::unique_ptr<ObjectPenetration> penetration;
  };
  // What the optimization leaves for one target.
  struct Optimized {
    std::vector<double> q, q_init;
    OptimizerReport report;
    std::vector<double> term_means, term_iterations;  // weighted energy means every 10 iterations
    double seconds = 0;  // synthesis time (on the GPU the whole batch's)
    std::vector<std::int64_t> restarted;  // poses started again, per round
    double cpu_seconds = 0;  // CPU backend: the process's CPU time of the synthesis
    // CPU backend, an object the job's energies were not prepared with (several objects, a
    // dataset): this target's own energies, prepared with its object, which measure() reads.
    std::vector<WeightedEnergy> energies;
  };
  // The final state of one target's poses: what a run folder's arrays hold.
  struct Measured {
    std::vector<double> pregrasp, squeeze;                 // [B][D]
    std::vector<double> points, normals, hand_points;      // [B][m][3]
    std::vector<double> energy_table;                      // [B][E] unweighted
    std::vector<double> cost, epsilon, epsilon_task, depth, touching;  // [B]
    std::vector<double> epsilon_support;                               // [B], or empty (gws.epsilon_support off)
    std::vector<double> epsilon_t_support;                             // [B], likewise: eps_t's
    double energy_start = 0;
  };

  // ---- for drivers of many batches (job.dataset) ----
  // The energies' setup: directions, task, contact model; the object itself for a one-object run.
  SynthesisSetup make_setup() const;
  // Lets every energy learn the run's setup; once, before optimize.
  void prepare(const std::string& where);
  // The query structures of one object (const: several threads may build at once).
  Target make_target(std::int64_t index, TriangleMesh mesh) const;
  // Optimizes `batch` poses on every target (one GPU launch for all on the CUDA backend),
  // target t from initial poses seeded by seeds[t]; `cuda_timing` gets the GPU's figures.
  std::vector<Optimized> optimize(const std::vector<Target>& targets, const std::vector<std::uint64_t>& seeds,
                                  const JobContext& context, nlohmann::json& cuda_timing);
  // Final costs, contacts, epsilon, penetration, pregrasp and squeeze poses (thread-safe).
  Measured measure(const Target& target, const Optimized& result) const;
  // The evaluator's verdicts on measured poses (thread-safe); empty without an evaluator.
  std::vector<PoseOutcome> simulate(const TriangleMesh& mesh, const std::vector<double>& grasp,
                                    const Measured& measured) const;
  bool has_evaluator() const { return evaluator_ != nullptr; }
  bool uses_cuda() const { return use_cuda_; }
  std::int64_t batch() const { return batch_; }
  const Kinematics& kinematics() const { return *kinematics_; }
  const std::vector<std::string>& finger_names() const { return finger_names_; }
  const std::vector<WeightedEnergy>& energies() const { return energies_; }
  // The job's blocks as JSON text (hand, task, energies, ...), absolute paths.
  const std::string& settings() const { return settings_; }

 private:
  // Both fill `out` (one entry per target).
  void optimize_on_cpu(const JobContext& context, const std::vector<Target>& targets, std::vector<Optimized>& out);
  // Refuses a CPU run whose memory would not fit, before any of the work (see .cc).
  void check_cpu_memory(const std::string& where);
  // False when "auto" finds a part without a CUDA path (then nothing has run).
  bool optimize_on_cuda(const JobContext& context, const SynthesisSetup& setup, const std::vector<Target>& targets,
                        std::vector<Optimized>& out, nlohmann::json& timing);
  // Rounds of restarts (key `restarts`): the poses of each target whose balanced squeeze
  // leaves a net wrench (squeeze.h) start again from new initial poses (target t's from a
  // seed derived from seeds[t]); `seconds` grows. Returns each round's poses and seconds.
  nlohmann::json restart_unbalanced(const JobContext& context, const SynthesisSetup& setup,
                                    const std::vector<Target>& targets, const std::vector<std::uint64_t>& seeds,
                                    std::vector<Optimized>& results);
  // Which of the poses `candidates` (indices into poses [B][D]) cannot balance their squeeze.
  std::vector<std::int64_t> unbalanced_poses(const Target& target, const std::vector<double>& poses,
                                             const std::vector<std::int64_t>& candidates) const;
  // New instances of the job's energies, prepared with the target's object (for energies that
  // query the object themselves, e.g. DexGraspNet's), so that objects optimized one after
  // another on the CPU each have theirs.
  std::vector<WeightedEnergy> energies_for(const Target& target) const;
  // Final state, metrics and the run folder `dir` of one target; returns its metrics.
  nlohmann::json write_run(const Target& target, const Optimized& result, const nlohmann::json& cuda_timing,
                           const std::string& dir, const JobContext& context);
  // Simulates and updates the run folder; returns its metrics with the success rate.
  nlohmann::json evaluate_target(const Target& target, const std::string& dir, bool quiet) const;

  std::string name_, output_;
  std::unique_ptr<GeometryBuilder> builder_;
  std::unique_ptr<PenetrationMeter> meter_;
  std::unique_ptr<Directions> directions_;  // of the task energy, kept from prepare()
  std::unique_ptr<Directions> metric_directions_;  // of epsilon and epsilon_t
  std::unique_ptr<TaskEpsilon> task_epsilon_;      // epsilon_t over them (after prepare)
  std::int64_t batch_;
  std::uint64_t seed_;
  std::unique_ptr<Kinematics> kinematics_;
  std::vector<Target> targets_;
  TaskWrenchSpace tws_;
  std::vector<std::string> finger_names_;
  std::vector<int> fingers_;
  Friction friction_;
  InitSpec init_;
  Articulation articulation_;
  std::unique_ptr<Evaluator> evaluator_;
  std::unique_ptr<ContactModel> contact_, exact_contact_;
  std::int64_t samples_, metric_samples_;
  bool normalize_;
  bool epsilon_support_ = false;  // also Eq. 3's epsilon and eps_t through the support function (gws.h, task.h)
  double touch_threshold_;
  bool use_cuda_ = false;   // every stage of the optimization on the GPU
  bool fall_back_ = false;  // backend "auto": the CPU when a part has no CUDA path
  SqueezeSettings squeeze_;      // pregrasp and squeeze poses (squeeze.h)
  int restarts_ = 0;             // rounds of restarting poses that cannot hold themselves
  double restart_imbalance_ = 0;  // the squeeze's relative net wrench above which a pose restarts
  std::vector<WeightedEnergy> energies_;
  std::vector<std::string> energy_blocks_, energy_paths_;  // to make energies_for() a target
  const Registry* registry_ = nullptr;
  std::string where_;  // the pipeline, from prepare()
  std::unique_ptr<Optimizer> optimizer_;
  std::string settings_;  // the job's blocks as JSON text, for the summary (object_index: the first target's)
};

}  // namespace dexwrench
