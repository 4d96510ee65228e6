// energy.distance: pulls the fingers' contact points onto the object (paper Sec. IV-C).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dexwrench/energy.h"
#include "dexwrench/error.h"
#include "dexwrench/registry.h"
#include "distance_kernels.cuh"

namespace dexwrench {
namespace {

class DistanceEnergy final : public Energy {
 public:
  double sphere_distance_horizon() const override { return 0; }  // reads no sphere distance
  DistanceEnergy(bool to_sphere_surface, double gap) : to_sphere_surface_(to_sphere_surface), gap_(gap) {}

  void prepare(const SynthesisSetup& setup) override {
    radii_.clear();
    for (int f : setup.fingers) radii_.push_back(setup.hand.fingers[f].radius);
  }

  // "sphere": sum_i (d_i - r_i - gap)^2, the contact sphere touching the surface;
  // "center": sum_i |x_i - p_i|^2, the paper's E_d (the sphere centre on the surface).
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override {
    const int m = poses.contacts;
    const distance::Params<double> params{to_sphere_surface_, gap_, radii_.data()};
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      const std::int64_t c = m * b;
      cost[b] = distance::pose_cost(
          params, m, distance::rows_of(poses.contact_points, 3 * c), distance::rows_of(poses.surface_points, 3 * c),
          distance::rows_of(poses.contact_distance, c),
          gradient ? distance::rows_of(gradient->contact_points, 3 * c) : nullptr,
          gradient ? distance::rows_of(gradient->surface_points, 3 * c) : nullptr,
          gradient ? distance::rows_of(gradient->contact_distance, c) : nullptr);
    }
  }

  // The radii on the device; the kernel is the same pose_cost in float.
  bool prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) override {
    (void)setup, (void)max_batch;
#ifndef DEXWRENCH_WITH_CUDA
    return false;
#else
    const std::vector<float> radii(radii_.begin(), radii_.end());
    radii_device_.upload(radii);
    return true;
#endif
  }

  void evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                     void* stream) const override {
    require(poses.contacts == static_cast<int>(radii_.size()),
            "energy.distance: prepared for " + std::to_string(radii_.size()) + " contacts, evaluated with " +
                std::to_string(poses.contacts));
    distance::CudaArgs a;
    a.params = {to_sphere_surface_, static_cast<float>(gap_), radii_device_.data()};
    a.batch = poses.batch;
    a.m = poses.contacts;
    a.x = poses.contact_points;
    a.p = poses.surface_points;
    a.d = poses.contact_distance;
    a.cost = cost;
    if (gradient) {
      a.gx = gradient->contact_points;
      a.gp = gradient->surface_points;
      a.gd = gradient->contact_distance;
    }
    distance::launch_cuda(a, stream);
  }

 private:
  bool to_sphere_surface_;
  double gap_;
  std::vector<double> radii_;
  DeviceArray<float> radii_device_;  // [m]
};

}  // namespace

#ifndef DEXWRENCH_WITH_CUDA
void distance::launch_cuda(const CudaArgs&, void*) { throw Error("energy.distance: built without CUDA"); }
#endif

namespace plugins {

void register_energy_distance(Registry& registry) {
  registry.add<Energy>(
      {"energy.distance", "pulls each task finger onto the object: sum of squared gaps (m^2)",
       {string_key("target", "sphere", {"sphere", "center"},
                   "sphere: the contact sphere's surface touches (d = r + gap); center: the paper's |x - p|^2"),
        number_key("gap", 0.0, -0.01, 0.05, "extra distance kept between sphere and surface, metres")},
       [](const Config& c) {
         return std::make_unique<DistanceEnergy>(c.string("target") == "sphere", c.number("gap"));
       }});
}

}  // namespace plugins
}  // namespace dexwrench
