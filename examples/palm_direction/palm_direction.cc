// energy.palm_direction: keeps the palm facing a given direction.
//
// An example of a dexwrench plugin built outside the dexwrench tree (README.md says how).
// For each pose, with R the root rotation (q[3:7], quaternion w x y z) and a the palm
// normal in the root link's frame (the first column of the hand's palm rotation), the
// palm normal in the object frame is n = R a and
//
//   E = 1 - n . t,        t = towards / |towards|,     E in [0, 2] (0: facing `towards`)
//
// Gradient, in tangent coordinates (kinematics.h): the rotation is perturbed on the
// right, R(q ⊕ δ) = R exp([ω]×) with ω = δ[3:6], so n(ω) = R a + R (ω × a) + O(ω²) and
//
//   dE/dω = -(a × Rᵀ t) = (Rᵀ t) × a,        dE/d(translation) = dE/d(joints) = 0.
#include <cassert>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "dexwrench/energy.h"
#include "dexwrench/error.h"
#include "dexwrench/math.h"
#include "dexwrench/registry.h"

namespace palm_direction {
namespace {

using dexwrench::Vec3;

// The rotation matrix (row-major) of a quaternion w x y z of any non-zero norm, as the
// kinematics computes it (identity for a zero quaternion).
void rotation_of(const double* quat, double* r) {
  const double n2 = quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3];
  const double s = n2 > 0 ? 2.0 / n2 : 0.0;
  const double w = quat[0], x = quat[1], y = quat[2], z = quat[3];
  r[0] = 1 - s * (y * y + z * z);
  r[1] = s * (x * y - w * z);
  r[2] = s * (x * z + w * y);
  r[3] = s * (x * y + w * z);
  r[4] = 1 - s * (x * x + z * z);
  r[5] = s * (y * z - w * x);
  r[6] = s * (x * z - w * y);
  r[7] = s * (y * z + w * x);
  r[8] = 1 - s * (x * x + y * y);
}

Vec3<double> times(const double* r, Vec3<double> v) {  // R v
  return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
          r[6] * v.x + r[7] * v.y + r[8] * v.z};
}

Vec3<double> transpose_times(const double* r, Vec3<double> v) {  // Rᵀ v
  return {r[0] * v.x + r[3] * v.y + r[6] * v.z, r[1] * v.x + r[4] * v.y + r[7] * v.z,
          r[2] * v.x + r[5] * v.y + r[8] * v.z};
}

class PalmDirection final : public dexwrench::Energy {
 public:
  explicit PalmDirection(Vec3<double> towards) : towards_(towards) {}
  // It reads no sphere distance: far spheres may get cheap bounds (energy.h).
  double sphere_distance_horizon() const override { return 0; }

  // Reads the palm normal; refuses a hand whose palm frame is not on the root link
  // (its pose would need the link poses of forward kinematics, which energies do not get).
  void prepare(const dexwrench::SynthesisSetup& setup) override {
    const dexwrench::HandModel& hand = setup.hand;
    dexwrench::require(hand.palm.link == 0,
                       "energy.palm_direction: the palm frame of hand '" + hand.name + "' is on link '" +
                           hand.links[hand.palm.link].name + "', not on the root link '" +
                           hand.links[0].name + "'; this energy needs the palm on the root link");
    const auto& r = hand.palm.pose.rotation;  // row-major; columns: normal, thumb, finger
    normal_ = {r[0], r[3], r[6]};
    q_size_ = hand.q_size();
    tangent_size_ = hand.tangent_size();
  }

  void evaluate(const dexwrench::PoseBatch& poses, double* cost,
                dexwrench::PoseBatchGradient* gradient) const override {
    assert(poses.tangent == tangent_size_ && "evaluate before prepare, or for another hand");
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      double r[9];
      rotation_of(poses.q + q_size_ * b + 3, r);
      const Vec3<double> n = times(r, normal_);
      cost[b] = 1 - dexwrench::dot(n, towards_);
      if (gradient) {
        // dE/dω = (Rᵀ t) × a: the rotation part of the tangent gradient.
        const Vec3<double> g = dexwrench::cross(transpose_times(r, towards_), normal_);
        dexwrench::add3(gradient->tangent + tangent_size_ * b + 3, g);
      }
    }
  }

 private:
  Vec3<double> towards_;              // t, unit, object frame
  Vec3<double> normal_{1, 0, 0};      // a, unit, root link frame
  int q_size_ = 0, tangent_size_ = 0;
};

// The only function that talks to the registry: the descriptor (name, summary, keys
// with their types and ranges) and a factory that checks what the keys cannot.
void register_plugins(dexwrench::Registry& registry) {
  registry.add<dexwrench::Energy>(
      {"energy.palm_direction",
       "keeps the palm facing a direction: 1 - cos(angle between the palm normal and `towards`)",
       {dexwrench::required(dexwrench::numbers_key(
           "towards", {}, 3, "direction the palm normal should point to, object frame (any length > 0)"))},
       [](const dexwrench::Config& config) {
         const std::vector<double>& t = config.numbers("towards");
         const Vec3<double> towards{t[0], t[1], t[2]};
         const double length = dexwrench::norm(towards);
         if (!(std::isfinite(length) && length > 1e-12)) {
           std::ostringstream got;
           got << "[" << t[0] << ", " << t[1] << ", " << t[2] << "]";
           throw dexwrench::Error(config.where("towards") + ": expected a non-zero direction, got " + got.str());
         }
         return std::make_unique<PalmDirection>((1.0 / length) * towards);
       }});
}

}  // namespace
}  // namespace palm_direction

// The library's one C entry point: registers the plugins and returns the ABI version.
DEXWRENCH_PLUGIN_ENTRY(palm_direction::register_plugins)
