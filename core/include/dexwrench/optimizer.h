// Optimizers: minimize a batch of independent problems on the hand-pose manifold.
//
// The synthesis job implements BatchProblem (kinematics -> queries -> energies ->
// gradient, for B poses at once); an optimizer plugin (kind "optimizer") consumes it:
//
//   auto optimizer = registry.create<Optimizer>(pipeline["optimizer"], "p.json: optimizer");
//   OptimizerReport report = optimizer->minimize(problem, q.data(), on_progress);
//
// Coordinates. A pose has ambient coordinates q [D] (hand pose: translation 3,
// quaternion wxyz 4, joints n) and tangent coordinates [T] (translation 3, rotation
// vector 3, joints n). Optimizers never add to q: they step in the tangent space and
// map back with `retract`, so a rotation stays a rotation and joints stay in their limits.
//
// Layouts (row-major, flat): q [B][D], delta and grad [B][T], cost [B], active [B].
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dexwrench/error.h"

namespace dexwrench {

// What a group of tangent coordinates is, so that optimizers can give each kind its
// own step size (metres for translation, radians for rotation and joints).
enum class TangentKind { kTranslation, kRotation, kJoints, kOther };

struct TangentGroup {
  TangentKind kind = TangentKind::kOther;
  int size = 0;
};

// A part of each pose's state that is not in q and that the problem draws at random:
// DexGraspNet's contact point indices, resampled every step. Between `propose` and `settle`
// evaluations see the proposals; `settle` keeps them for the poses an optimizer accepted
// and restores the others. Optimizers that do not propose never change it, so the cost
// stays a function of q.
class Resampling {
 public:
  virtual ~Resampling() = default;
  // Draws a proposal for each of the `batch` poses, seeded by `seed` (an optimizer's step).
  virtual void propose(std::uint64_t seed, std::int64_t batch) = 0;
  // keep [batch]: keep pose b's proposal where keep[b] != 0, else restore its previous state.
  virtual void settle(const unsigned char* keep, std::int64_t batch) = 0;
};

// B independent poses. Each pose's cost and gradient are a deterministic function of
// that pose's q alone, so optimizers may skip poses that cannot have changed.
class BatchProblem {
 public:
  virtual ~BatchProblem() = default;
  virtual std::int64_t batch() const = 0;  // B
  virtual int ambient_dim() const = 0;     // D
  virtual int tangent_dim() const = 0;     // T

  // cost [B] always; grad [B][T] when non-null, in tangent coordinates:
  // grad = d cost(q ⊕ delta) / d delta at delta = 0. With `active` [B] non-null only
  // the poses with active[b] != 0 are evaluated; the others' cost and grad are left
  // untouched. A non-finite cost marks a pose that cannot be evaluated there.
  // At a bound the retract clamps to, give the projected gradient (0 for a component
  // whose descent step -grad would be clamped away): per-group normalization and
  // L-BFGS memories are misled by a gradient that no step can follow.
  // Need not be thread-safe: optimizers call it from one thread.
  virtual void evaluate(const double* q, double* cost, double* grad,
                        const unsigned char* active) = 0;

  // q_out = q ⊕ delta for `count` poses (q, q_out [count][D], delta [count][T]),
  // clamping to bounds included. The same map for every pose, so an optimizer may
  // retract a single pose (count 1). q_out does not overlap q.
  virtual void retract(const double* q, const double* delta, double* q_out,
                       std::int64_t count) const = 0;

  // Consecutive groups of tangent coordinates, sizes summing to T: the hand pose has
  // {translation 3, rotation 3, joints of each finger}. Optimizers normalize the
  // gradient per group and take step sizes per kind. Default: one kOther group.
  virtual std::vector<TangentGroup> tangent_groups() const {
    return {{TangentKind::kOther, tangent_dim()}};
  }

  // The problem's random state outside q, or null when the cost is a function of q alone.
  virtual Resampling* resampling() { return nullptr; }
};

// The GPU twin of BatchProblem (device.h): float32 buffers on the device, one stream.
// An evaluation takes N poses, N a multiple of B: row i is a variant of pose i % B (its
// object, its task), so an optimizer can evaluate several candidates of every pose in one
// call. evaluate and retract only queue work on stream() (no allocation, no
// synchronization), so an optimizer may capture them in a CUDA graph.
class DeviceBatchProblem {
 public:
  virtual ~DeviceBatchProblem() = default;
  virtual std::int64_t batch() const = 0;  // B
  virtual int ambient_dim() const = 0;     // D
  virtual int tangent_dim() const = 0;     // T
  virtual std::vector<TangentGroup> tangent_groups() const {
    return {{TangentKind::kOther, tangent_dim()}};
  }
  virtual void* stream() const = 0;  // a cudaStream_t
  // Makes room for evaluations of up to `rows` poses (allocates; call before capturing).
  virtual void reserve(std::int64_t rows) = 0;
  // cost [N] and, when non-null, grad [N][T] at q [N][D] (device pointers).
  virtual void evaluate(const float* q, std::int64_t N, float* cost, float* grad) = 0;
  // q_out [N][D] = q ⊕ delta (delta [N][T]), clamped to bounds; q_out does not overlap q.
  virtual void retract(const float* q, const float* delta, float* q_out, std::int64_t N) = 0;

  // The problem's random state outside q (BatchProblem::resampling's meaning), or null when
  // the cost is a function of q alone. The state lives on the host: an optimizer calls
  // propose and settle from the host (settle with a host mask [B]) while no evaluation is
  // queued on stream() (after synchronizing it), so the problem may copy the state to the
  // device asynchronously when it evaluates. Row i of an evaluation of N > B rows sees
  // pose i % B's state.
  virtual Resampling* resampling() { return nullptr; }
};

// Progress of one `minimize`, for display: `done` of `total` units of work (the
// optimizer's iterations, or poses for an optimizer that solves one pose after another)
// and the mean cost over the batch as it stands.
struct OptimizerProgress {
  std::int64_t done = 0, total = 0;
  double mean_cost = 0;
  // The current poses [B][ambient] when the optimizer advances the whole batch together
  // (done = iterations); null when it works pose by pose (done = poses).
  const double* q = nullptr;
  // The CUDA backend: the current poses [B][D] in float32 on the device instead.
  const float* device_q = nullptr;
};
using ProgressCallback = std::function<void(const OptimizerProgress&)>;

// Why a pose's optimization stopped, for scripts to branch on (summary.json's
// optimizer.termination; the names are termination_name's).
enum class Termination {
  kConverged,       // a tolerance was met (cost change, gradient or step)
  kIterationLimit,  // the iteration or evaluation budget was spent
  kNoProgress,      // stopped early: no pose improved for a while (patience)
  kFailure,         // the method gave up (line search failure, round-off)
};
inline constexpr int kTerminationCount = 4;
// "converged", "iteration_limit", "no_progress", "failure".
const char* termination_name(Termination termination);

// What one `minimize` did, in the manner of Ceres's Solver::Summary.
struct OptimizerReport {
  // Mean cost over the batch at the start (entry 0) and after each iteration; a pose
  // that stopped early counts with its last cost. One "iteration" is the optimizer's
  // own (its README says what it is), so compare optimizers by `evaluations` too.
  std::vector<double> mean_cost;
  std::int64_t iterations = 0;   // the most that any pose ran
  std::int64_t evaluations = 0;  // pose evaluations, with or without gradient
  std::int64_t calls = 0;        // calls of BatchProblem::evaluate
  // The batch's reason: the most common over its poses (the first in enum order on a tie).
  Termination termination = Termination::kIterationLimit;
  std::int64_t poses_by_termination[kTerminationCount] = {};  // how many poses stopped each way
  std::string message;   // the method's own words, e.g. "CONVERGENCE: 98, NO_CONVERGENCE: 2; 7 restarts"
  double seconds = 0;    // wall time of the call (set by whoever timed it: the synthesis job)

  double initial_cost() const { return mean_cost.empty() ? 0.0 : mean_cost.front(); }
  double final_cost() const { return mean_cost.empty() ? 0.0 : mean_cost.back(); }
  // Counts `poses` poses as stopped by `why` and updates `termination`.
  void tally(Termination why, std::int64_t poses = 1);
  // One line: "converged (98 of 100 poses), 312 iterations, 4100 evaluations, cost 1.2 -> 0.034, 2.1 s".
  std::string brief_report() const;
};

class Optimizer {
 public:
  static constexpr const char* kKind = "optimizer";
  virtual ~Optimizer() = default;
  // Minimizes every pose of the batch in place: q [B][D] holds the start on entry and
  // the result on return. `on_progress` may be empty. Throws Error when the problem's
  // shape does not suit the optimizer (e.g. groups not summing to T).
  virtual OptimizerReport minimize(BatchProblem& problem, double* q,
                                   const ProgressCallback& on_progress) const = 0;

  // The CUDA backend: the same method with every stage on the device. q (device,
  // [B][D] float32) holds the start on entry and the result on return; progress comes
  // every so many iterations with `device_q` set. has_cuda() is false for optimizers
  // without a CUDA twin, whose minimize_cuda throws Error.
  virtual bool has_cuda() const { return false; }
  virtual OptimizerReport minimize_cuda(DeviceBatchProblem& problem, float* q,
                                        const ProgressCallback& on_progress) const {
    (void)problem, (void)q, (void)on_progress;
    throw Error("this optimizer has no CUDA backend");
  }
};

// ---- helpers shared by optimizers -------------------------------------------------

// The problem's groups after checking that they tile the tangent space; throws Error.
inline std::vector<TangentGroup> checked_tangent_groups(const BatchProblem& problem) {
  require(problem.batch() >= 0 && problem.ambient_dim() > 0 && problem.tangent_dim() > 0,
          "optimizer: problem has batch " + std::to_string(problem.batch()) + ", ambient dim " +
              std::to_string(problem.ambient_dim()) + ", tangent dim " +
              std::to_string(problem.tangent_dim()) + " (expected B >= 0, D > 0, T > 0)");
  std::vector<TangentGroup> groups = problem.tangent_groups();
  int total = 0;
  for (const TangentGroup& group : groups) {
    require(group.size > 0, "optimizer: a tangent group has size " + std::to_string(group.size));
    total += group.size;
  }
  require(total == problem.tangent_dim(),
          "optimizer: tangent groups sum to " + std::to_string(total) + ", tangent dim is " +
              std::to_string(problem.tangent_dim()));
  return groups;
}

// Evaluates one pose of a batch at a time, for optimizers that solve poses one after
// another (Ceres, NLopt own their loops, and evaluate need not be thread-safe).
// Counts what it does into `report`.
class SinglePoseEvaluator {
 public:
  // `q` [B][D]: fills the rows of the poses not being evaluated.
  SinglePoseEvaluator(BatchProblem& problem, const double* q, OptimizerReport& report)
      : problem_(problem),
        batch_(problem.batch()),
        D_(problem.ambient_dim()),
        T_(problem.tangent_dim()),
        q_(q, q + batch_ * D_),
        cost_(batch_),
        grad_(batch_ * T_),
        active_(batch_, 0),
        report_(report) {}

  // Cost of pose `b` at x [D]; its tangent gradient into grad [T] when non-null.
  double evaluate(std::int64_t b, const double* x, double* grad) {
    std::copy(x, x + D_, q_.begin() + b * D_);
    active_[b] = 1;
    problem_.evaluate(q_.data(), cost_.data(), grad ? grad_.data() : nullptr, active_.data());
    active_[b] = 0;
    report_.evaluations += 1;
    report_.calls += 1;
    if (grad) std::copy(grad_.begin() + b * T_, grad_.begin() + (b + 1) * T_, grad);
    return cost_[b];
  }

 private:
  BatchProblem& problem_;
  std::int64_t batch_;
  int D_, T_;
  std::vector<double> q_, cost_, grad_;
  std::vector<unsigned char> active_;
  OptimizerReport& report_;
};

// Every pose's cost at q (one call), counted into `report`: the start of optimizers that
// solve one pose after another.
std::vector<double> start_costs(BatchProblem& problem, const double* q, OptimizerReport& report);

// `report.mean_cost` and `iterations` from per-pose cost histories ([start, after each
// iteration]); a pose that stopped early counts with its last cost.
void record_histories(const std::vector<std::vector<double>>& history, OptimizerReport& report);

// Mean of a batch of costs (0 for an empty batch).
inline double mean_of(const std::vector<double>& costs) {
  double sum = 0;
  for (const double c : costs) sum += c;
  return costs.empty() ? 0.0 : sum / static_cast<double>(costs.size());
}

}  // namespace dexwrench
