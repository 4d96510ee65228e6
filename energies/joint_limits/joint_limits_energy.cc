// energy.joint_limits: keeps joints away from their limits.
#include <memory>
#include <vector>

#include "dexwrench/energy.h"
#include "dexwrench/registry.h"

namespace dexwrench {
namespace {

class JointLimitsEnergy final : public Energy {
 public:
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
      double e = 0;
      for (int j = 0; j < n; ++j) {
        const double q = poses.q[D * b + 7 + j];
        const double below = lower_[j] + margin_ - q, above = q - upper_[j] + margin_;
        double g = 0;
        if (below > 0) {
          e += below * below;
          g -= 2 * below;
        }
        if (above > 0) {
          e += above * above;
          g += 2 * above;
        }
        if (gradient) gradient->tangent[T * b + 6 + j] += g;
      }
      cost[b] = e;
    }
  }

 private:
  double margin_;
  std::vector<double> lower_, upper_;
};

}  // namespace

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
