// energy.penetration: keeps the hand's collision spheres out of the object.
#include <algorithm>
#include <memory>

#include "dexwrench/energy.h"
#include "dexwrench/registry.h"

namespace dexwrench {
namespace {

class PenetrationEnergy final : public Energy {
 public:
  explicit PenetrationEnergy(double margin) : margin_(margin) {}
  void prepare(const SynthesisSetup&) override {}

  // sum_s max(0, r_s + margin - d_s): how deep each sphere reaches into the object (m).
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override {
    const int S = poses.spheres;
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      double e = 0;
      for (int s = 0; s < S; ++s) {
        const double depth = poses.sphere_radii[s] + margin_ - poses.sphere_distance[S * b + s];
        if (depth <= 0) continue;
        e += depth;
        if (gradient) gradient->sphere_distance[S * b + s] -= 1.0;
      }
      cost[b] = e;
    }
  }

 private:
  double margin_;
};

}  // namespace

namespace plugins {

void register_energy_penetration(Registry& registry) {
  registry.add<Energy>(
      {"energy.penetration", "hand-object penetration: sum over collision spheres of max(0, r + margin - d), metres",
       {number_key("margin", 0.0, 0.0, 0.05, "distance kept between spheres and the object, metres")},
       [](const Config& c) { return std::make_unique<PenetrationEnergy>(c.number("margin")); }});
}

}  // namespace plugins
}  // namespace dexwrench
