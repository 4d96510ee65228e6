// energy.penetration: keeps the hand's collision spheres out of the object.
#include <algorithm>
#include <memory>

#include "dexwrench/energy.h"
#include "dexwrench/error.h"
#include "dexwrench/registry.h"
#include "penetration_kernels.cuh"

namespace dexwrench {
namespace {

class PenetrationEnergy final : public Energy {
 public:
  explicit PenetrationEnergy(double margin) : margin_(margin) {}
  void prepare(const SynthesisSetup& setup) override {
    for (const auto& sphere : setup.hand.spheres) largest_radius_ = std::max(largest_radius_, sphere.radius);
  }
  // A sphere farther than r + margin costs nothing: beyond the largest, no distance matters.
  double sphere_distance_horizon() const override { return largest_radius_ + margin_; }

  // sum_s max(0, r_s + margin - d_s): how deep each sphere reaches into the object (m).
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override {
    const int S = poses.spheres;
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      cost[b] = penetration::pose_cost(S, margin_, poses.sphere_radii, poses.sphere_distance + S * b,
                                       gradient ? gradient->sphere_distance + S * b : nullptr);
    }
  }

  // Nothing to upload: the radii come with the device batch.
  bool prepare_cuda(const SynthesisSetup&, std::int64_t) override {
#ifndef DEXWRENCH_WITH_CUDA
    return false;
#else
    return true;
#endif
  }

  void evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                     void* stream) const override {
    penetration::CudaArgs a;
    a.batch = poses.batch;
    a.spheres = poses.spheres;
    a.margin = static_cast<float>(margin_);
    a.radii = poses.sphere_radii;
    a.distance = poses.sphere_distance;
    a.cost = cost;
    a.gd = gradient ? gradient->sphere_distance : nullptr;
    penetration::launch_cuda(a, stream);
  }

 private:
  double margin_;
  double largest_radius_ = 0;
};

}  // namespace

#ifndef DEXWRENCH_WITH_CUDA
void penetration::launch_cuda(const CudaArgs&, void*) { throw Error("energy.penetration: built without CUDA"); }
#endif

namespace plugins {

void register_energy_penetration(Registry& registry) {
  registry.add<Energy>(
      {"energy.penetration", "hand-object penetration: sum over collision spheres of max(0, r + margin - d), metres",
       {number_key("margin", 0.0, 0.0, 0.05, "distance kept between spheres and the object, metres")},
       [](const Config& c) { return std::make_unique<PenetrationEnergy>(c.number("margin")); }});
}

}  // namespace plugins
}  // namespace dexwrench
