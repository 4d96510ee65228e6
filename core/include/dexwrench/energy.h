// Energies of hand pose synthesis (paper Sec. IV-C): plugins of kind "energy".
//
// One evaluation of B poses runs kinematics and object queries once, then hands every
// energy the same read-only `PoseBatch`: the hand's contact points x, the closest
// object points p and inward normals n there, signed distances, and the collision
// sphere centres. An energy writes its cost per pose and, when asked, adds its
// partial derivatives into a `PoseBatchGradient`; the composer (the synthesis job)
// owns the weights and the sum, and chains the adjoints back to the pose:
//
//   dE/dx  +=  dE/dp · dp/dx + dE/dn · dn/dx + dE/dd · dd/dx   (object queries)
//   dE/dq  <-  kinematics backward of dE/dx and dE/dspheres, + direct dE/dq terms
//
// Like a Ceres cost function: cost always, derivatives only when asked, and an energy
// never weights or sums itself.
//
//   class PalmUp final : public Energy {
//     void prepare(const SynthesisSetup& setup) override { ... }
//     void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* grad) const override;
//   };
#pragma once

#include <cstdint>
#include <vector>

#include "dexwrench/contact_model.h"
#include "dexwrench/device.h"
#include "dexwrench/geometry.h"
#include "dexwrench/gws.h"
#include "dexwrench/hand.h"
#include "dexwrench/kinematics.h"
#include "dexwrench/mesh.h"
#include "dexwrench/optimizer.h"
#include "dexwrench/task.h"

namespace dexwrench {

// What a run is about, handed to every energy once before it is evaluated.
struct SynthesisSetup {
  const HandModel& hand;
  const Kinematics& kinematics;
  std::vector<int> fingers;         // [m] indices into hand.fingers, contact order
  const TaskWrenchSpace& tws;
  Friction friction;
  const ContactModel& contact;      // the support mapping of the task energy
  const Directions& directions;     // the K directions u_k shared by every pose
  bool normalize = true;            // contact position normalization
  // The object of a one-object run and its query structure, for energies that query the
  // object at points of their own (DexGraspNet's contact candidates, object surface
  // samples). Null with several objects in one batch (and in setups made by hand): on the
  // CPU, where such objects run one after another, each object then gets new instances of
  // the energies prepared with it; on the GPU they share one launch, stay null, and
  // `objects` lists them.
  const TriangleMesh* object = nullptr;
  const ObjectGeometry* geometry = nullptr;
  // The objects of one GPU launch of several (given to prepare_cuda only; empty otherwise),
  // for energies whose CUDA path reads each pose's own object: the batch's poses lie on
  // them in this order, `poses` each, so pose p is on the object whose range holds it, and
  // row i of a device evaluation is pose i % (their sum) (DevicePoseBatch::poses). Each
  // object's query structure is prepared for CUDA; make_set_cuda queries every row on its
  // own object in one launch.
  struct LaunchObject {
    const TriangleMesh* mesh = nullptr;          // the whole object (as `object`)
    const ObjectGeometry* geometry = nullptr;    // its contact queries (as `geometry`)
    std::int64_t poses = 0;
  };
  std::vector<LaunchObject> objects = {};
  // [sum of poses] each pose's index into `objects` (for make_set_cuda and per-row lookups).
  std::vector<std::int32_t> pose_objects() const {
    std::vector<std::int32_t> out;
    for (std::size_t k = 0; k < objects.size(); ++k) out.insert(out.end(), objects[k].poses, static_cast<std::int32_t>(k));
    return out;
  }
};

// The state of B poses at one evaluation (read-only for energies). Layouts row-major.
struct PoseBatch {
  std::int64_t batch = 0;
  int contacts = 0;  // m
  int spheres = 0;   // S
  int tangent = 0;   // T
  const double* q = nullptr;                 // [B][D]
  const double* contact_points = nullptr;    // [B][m][3] x: the fingers' contact points
  const double* surface_points = nullptr;    // [B][m][3] p: closest object points to x
  const double* surface_normals = nullptr;   // [B][m][3] n: inward unit normals at p
  const double* contact_distance = nullptr;  // [B][m]    signed distance of x (> 0 outside)
  const double* sphere_centres = nullptr;    // [B][S][3]
  const double* sphere_radii = nullptr;      // [S]
  const double* sphere_distance = nullptr;   // [B][S]    signed distance of the centres
  const unsigned char* active = nullptr;     // [B] or null: only poses with active[b] != 0 matter
  // [batch] which pose of the problem each row is (null: row b is pose b). Rows are a subset
  // when an optimizer evaluates some poses only; energies with per-pose state index by it.
  const std::int64_t* rows = nullptr;
  std::int64_t pose_of(std::int64_t b) const { return rows == nullptr ? b : rows[b]; }
  bool is_active(std::int64_t b) const { return active == nullptr || active[b] != 0; }
};

// Partial derivatives energies add into (zeroed by the composer, same layouts).
struct PoseBatchGradient {
  double* contact_points = nullptr;    // [B][m][3] dE/dx, with p, n, d held fixed
  double* surface_points = nullptr;    // [B][m][3] dE/dp
  double* surface_normals = nullptr;   // [B][m][3] dE/dn
  double* contact_distance = nullptr;  // [B][m]    dE/dd
  double* sphere_centres = nullptr;    // [B][S][3] dE/dc, with the distances held fixed
  double* sphere_distance = nullptr;   // [B][S]    dE/dd of the centres
  double* tangent = nullptr;           // [B][T]    direct dE/d(q ⊕ δ) terms (joint limits)
};

class Energy {
 public:
  static constexpr const char* kKind = "energy";
  virtual ~Energy() = default;
  // Called once per run (and once per object on new instances, see `object`); throws Error
  // (naming what is wrong) for a setup it cannot serve.
  virtual void prepare(const SynthesisSetup& setup) = 0;
  // cost [B] (overwritten for active poses); adds derivatives when `gradient` is non-null.
  virtual void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const = 0;
  // A per-pose random state outside q that this energy draws from (optimizer.h: Resampling),
  // or null. The synthesis problem hands it to optimizers that propose and accept.
  virtual Resampling* resampling() { return nullptr; }
  // A distance beyond which this energy's cost and gradient do not depend on a sphere's
  // distance (after prepare): the problem may then give spheres that far a lower bound
  // (at least this large) instead of their distance (ObjectGeometry::signed_distance).
  // Infinity (the default): every sphere distance exact.
  virtual double sphere_distance_horizon() const { return kNoHorizon; }

  // The CUDA backend (device.h): the same function in float32 on the GPU. prepare_cuda is
  // called once after `prepare`, to allocate device buffers for up to `max_batch` poses;
  // it returns false when this energy has no CUDA kernels (or the build has no CUDA).
  // evaluate_cuda overwrites cost [B] and adds into `gradient` (when non-null), queueing
  // kernels on `stream` only: no allocation, no synchronization (it may be captured in a
  // CUDA graph).
  virtual bool prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) {
    (void)setup, (void)max_batch;
    return false;
  }
  virtual void evaluate_cuda(const DevicePoseBatch& poses, float* cost,
                             DevicePoseBatchGradient* gradient, void* stream) const {
    (void)poses, (void)cost, (void)gradient, (void)stream;
  }
};

}  // namespace dexwrench
