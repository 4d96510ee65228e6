// job.synthesis: task-oriented hand pose synthesis end to end (paper Sec. IV-B, IV-C).
//
// Composes a hand, an object, its geometry queries, a task (TWS, fingers, friction,
// initialization), a contact model, weighted energies and an optimizer; synthesizes
// a batch of poses; measures them (epsilon, epsilon_t, penetration depth, energies);
// and writes the run folder atomically.
#pragma once

#include <memory>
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
#include "synthesis_problem.h"

namespace dexwrench {

class Registry;

// The keys of job.synthesis (register.cc), also used to rebuild a run from its summary.
std::vector<ConfigKey> synthesis_keys();

class SynthesisJob final : public Job {
 public:
  SynthesisJob(const Registry& registry, const Config& config);
  int run(const JobContext& context) override;
  // Simulates the poses of a run folder made by this job: writes sim_*.npy and adds the
  // results to its summary.json (each file replaced atomically).
  void evaluate_run(const std::string& dir, bool quiet) const;
  // The evaluator's scene (MJCF) of pose `pose` of a run folder.
  std::string export_scene(const std::string& dir, std::int64_t pose) const;

 private:
  std::string name_, output_;
  std::int64_t batch_;
  std::uint64_t seed_;
  std::unique_ptr<Kinematics> kinematics_;
  TriangleMesh mesh_;
  std::unique_ptr<ObjectGeometry> geometry_;      // contact queries (the moving part)
  std::unique_ptr<ObjectGeometry> surroundings_;  // sphere distances, when fixed parts exist
  std::unique_ptr<ObjectPenetration> penetration_;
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
  double touch_threshold_;
  bool use_cuda_ = false;   // every stage of the optimization on the GPU
  bool fall_back_ = false;  // backend "auto": the CPU when a part has no CUDA path
  double squeeze_;  // m, fingertip travel of the squeeze (and pregrasp) pose
  std::vector<WeightedEnergy> energies_;
  std::unique_ptr<Optimizer> optimizer_;
  std::string settings_;  // the job's blocks as JSON text, for the summary
};

}  // namespace dexwrench
