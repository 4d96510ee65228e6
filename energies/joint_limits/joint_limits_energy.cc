// energy.joint_limits: keeps joints away from their limits.
#include <memory>
#include <string>
#include <vector>

#include "dexwrench/energy.h"
#include "dexwrench/error.h"
#include "dexwrench/registry.h"
#include "joint_limits_kernels.cuh"

namespace dexwrench {
namespace {

class JointLimitsEnergy final : public Energy {
 public:
  double sphere_distance_horizon() const override { return 0; }  // reads no sphere distance
  explicit JointLimitsEnergy(double margin) : margin_(margin) {}

  void prepare(const SynthesisSetup& setup) override {
    lower_.clear();
    upper_.clear();
    for (const HandDof& dof : setup.hand.dofs) {
      lower_.push_back(dof.lower);
      upper_.push_back(dof.upper);
    }
  }

  // sum_j max(0, lower_j + margin - q_j)^2 + max(0, q_j - upper_j + margin)^2 (rad^2).
  // Retraction clamps joints to their limits; this keeps them off the stops.
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override {
    const int n = static_cast<int>(lower_.size());
    const int D = 7 + n, T = poses.tangent;
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      cost[b] = joint_limits::pose_cost(n, margin_, lower_.data(), upper_.data(), poses.q + D * b,
                                        gradient ? gradient->tangent + T * b : nullptr);
    }
  }

  // The limits on the device; the kernel is the same pose_cost in float.
  bool prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) override {
    (void)setup, (void)max_batch;
#ifndef DEXWRENCH_WITH_CUDA
    return false;
#else
    const std::vector<float> lower(lower_.begin(), lower_.end()), upper(upper_.begin(), upper_.end());
    lower_device_.upload(lower);
    upper_device_.upload(upper);
    return true;
#endif
  }

  void evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                     void* stream) const override {
    const int n = static_cast<int>(lower_.size());
    require(poses.ambient == 7 + n && (gradient == nullptr || poses.tangent >= 6 + n),
            "energy.joint_limits: prepared for " + std::to_string(n) + " joints (q of " + std::to_string(7 + n) +
                " entries), evaluated with q of " + std::to_string(poses.ambient) + " and tangent of " +
                std::to_string(poses.tangent));
    joint_limits::CudaArgs a;
    a.batch = poses.batch;
    a.joints = n;
    a.tangent = poses.tangent;
    a.margin = static_cast<float>(margin_);
    a.lower = lower_device_.data();
    a.upper = upper_device_.data();
    a.q = poses.q;
    a.cost = cost;
    a.g = gradient ? gradient->tangent : nullptr;
    joint_limits::launch_cuda(a, stream);
  }

 private:
  double margin_;
  std::vector<double> lower_, upper_;
  DeviceArray<float> lower_device_, upper_device_;  // [n]
};

}  // namespace

#ifndef DEXWRENCH_WITH_CUDA
void joint_limits::launch_cuda(const CudaArgs&, void*) { throw Error("energy.joint_limits: built without CUDA"); }
#endif

namespace plugins {

void register_energy_joint_limits(Registry& registry) {
  registry.add<Energy>(
      {"energy.joint_limits",
       "joint limits: squared violation of [lower + margin, upper - margin] per joint (rad^2)",
       {number_key("margin", 0.05, 0.0, 0.5, "distance kept from each limit, radians (metres for prismatic joints)")},
       [](const Config& c) { return std::make_unique<JointLimitsEnergy>(c.number("margin")); }});
}

}  // namespace plugins
}  // namespace dexwrench
