// The only file of the synthesis job that talks to the registry.
#include <memory>

#include "dexwrench/registry.h"
#include "evaluate_job.h"
#include "synthesis_job.h"
#include "task_table_job.h"

namespace dexwrench {

std::vector<ConfigKey> synthesis_keys() {
  return {string_key("name", "synthesis", {}, "name shown in progress and the summary"),
          string_key("comment", "", {}, "free text for the reader (ignored)"),
        required(json_key("hand", "hand block, e.g. {\"type\": \"hand.urdf\", \"path\": \"hands/allegro/allegro.json\"}")),
        required(json_key("object", "object block (object.mesh or object.procedural)")),
        int_key("object_index", 0, 0, 100000, "which mesh of the object block"),
        int_key("object_count", 1, 0, 100000,
                "poses on this many meshes from object_index on, `batch` each, in one batch (0: all); "
                "the output then holds one run folder per object and objects.json"),
        json_key("geometry", "object query block (default geometry.embree with a 64-cell distance grid)"),
        json_key("penetration", "penetration depth block (default penetration.fcl)"),
        required(object_key(
            "task",
            {required(object_key("tws",
                                 {required(numbers_key("w", {}, 6, "task wrench direction [force; torque]")),
                                  number_key("gamma_deg", 180, 0, 180, "half-angle of the hyperspherical sector")},
                                 "the task wrench space")),
             required(json_key("fingers", "names of the fingers that make contact, in contact order, or \"all\"")),
             number_key("mu", 0.5, 1e-6, 10, "friction coefficient"),
             number_key("mu2", 0.0, 0.0, 10, "torsional friction (contact.sfc)"),
             json_key("init", "initial pose: palm_towards, palm_position, distance, roll_deg, tilt_deg, shift, joints"),
             object_key("articulation",
                        {string_key("type", "free", {"free", "hinge", "slide"}, "how the object may move in evaluation"),
                         numbers_key("axis", {0, 0, 1}, 3, "joint axis (object frame); the task moves the object towards +axis"),
                         numbers_key("anchor", {0, 0, 0}, 3, "a point on the hinge axis (m)")},
                        "for evaluation: how the object moves")},
            "what the hand must do")),
        json_key("contact", "contact model block (default contact.pcf, delta_deg 15)"),
        object_key("gws",
                   {int_key("samples", 100, 1, 10000000, "K directions of the task energy"),
                    bool_key("normalize", true, "contact position normalization"),
                    int_key("metric_samples", 20000, 100, 10000000, "K directions for epsilon and epsilon_t"),
                    bool_key("epsilon_support", false,
                             "also Eq. 3's epsilon and epsilon_t by the support function, refined from the samples "
                             "(epsilon_support, epsilon_t_support; about 40 ms of CPU a pose each at K = 20,000, one "
                             "walk when the TWS is the whole sphere; docs/gws.md)"),
                    number_key("touch_threshold", 0.005, 0, 0.1, "a finger counts as in contact within this distance (m)")},
                   "direction samples of the task energy and the metrics"),
        required(json_key("energies", "[{type, weight, ...keys}]")),
        json_key("optimizer", "optimizer block (default optimizer.greedy_gd)"),
        int_key("batch", 100, 1, 1000000, "number of poses"),
        int_key("seed", 0, 0, 1LL << 53, "seed of initialization and directions"),
        string_key("backend", "cpu", {"cpu", "cuda", "auto"},
                   "where the optimization runs: cpu (the reference), cuda (every stage on the GPU), "
                   "auto (cuda when this build and machine have a GPU)"),
        string_key("output", "results/run", {}, "run folder (replaced atomically)"),
        number_key("squeeze", 0.005, 0, 0.1,
                   "squeeze / pregrasp poses: touching fingertips pressed in / backed off this far along the normal (m), "
                   "on average over the fingers"),
        bool_key("squeeze_balance", true,
                 "per-finger squeeze depths whose commanded forces cancel on the object (false: equal depths)"),
        number_key("squeeze_force", 0, 0, 100,
                   "squeeze pose commanding this mean contact force per touching finger (N) through joint "
                   "servos of gain squeeze_kp: q + J^T f / kp; 0: press `squeeze` metres in along the normal"),
        number_key("squeeze_kp", 5, 1e-3, 1e6,
                   "position gain of the hand's joint servos (N m / rad) the force-based squeeze is computed for"),
        int_key("restarts", 0, 0, 100,
                "force closure: rounds in which the poses whose balanced squeeze leaves a net wrench above "
                "restart_imbalance (no force closure among the touching fingers) start again from new initial poses"),
        number_key("restart_imbalance", 0.1, 0, 10,
                   "the squeeze forces' relative net wrench |sum [f; r x f / L]| / sum |f_n| above which a pose restarts"),
        json_key("evaluator", "physics evaluation of the final poses, e.g. {\"type\": \"evaluator.mujoco\"}")};
}

}  // namespace dexwrench

namespace dexwrench::plugins {

void register_synthesis(Registry& registry) {
  registry.add<Job>(
      {"job.synthesis",
       "task-oriented hand pose synthesis: hand + object + task + energies + optimizer -> run folder",
       synthesis_keys(),
       [&registry](const Config& config) { return std::make_unique<SynthesisJob>(registry, config); }});
  registry.add<Job>(
      {"job.evaluate",
       "re-evaluate a run folder in simulation (dexwrench eval), or export one pose's scene (dexwrench mjcf)",
       EvaluateJob::keys(),
       [&registry](const Config& config) { return std::make_unique<EvaluateJob>(registry, config); }});
  registry.add<Job>(
      {"job.task_table",
       "an experiment over tasks x methods (Tables III, IV): synthesis + evaluation per cell, the table "
       "printed beside the paper's",
       TaskTableJob::keys(),
       [&registry](const Config& config) { return std::make_unique<TaskTableJob>(registry, config); }});
}

}  // namespace dexwrench::plugins
