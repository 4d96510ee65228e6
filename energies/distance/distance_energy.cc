// energy.distance: pulls the fingers' contact points onto the object (paper Sec. IV-C).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dexwrench/energy.h"
#include "dexwrench/registry.h"

namespace dexwrench {
namespace {

class DistanceEnergy final : public Energy {
 public:
  DistanceEnergy(bool to_sphere_surface, double gap) : to_sphere_surface_(to_sphere_surface), gap_(gap) {}

  void prepare(const SynthesisSetup& setup) override {
    radii_.clear();
    for (int f : setup.fingers) radii_.push_back(setup.hand.fingers[f].radius);
  }

  // "sphere": sum_i (d_i - r_i - gap)^2, the contact sphere touching the surface;
  // "center": sum_i |x_i - p_i|^2, the paper's E_d (the sphere centre on the surface).
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override {
    const int m = poses.contacts;
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      double e = 0;
      for (int i = 0; i < m; ++i) {
        const std::int64_t c = m * b + i;
        if (to_sphere_surface_) {
          const double r = poses.contact_distance[c] - radii_[i] - gap_;
          e += r * r;
          if (gradient) gradient->contact_distance[c] += 2 * r;
        } else {
          for (int j = 0; j < 3; ++j) {
            const double r = poses.contact_points[3 * c + j] - poses.surface_points[3 * c + j];
            e += r * r;
            if (gradient) {
              gradient->contact_points[3 * c + j] += 2 * r;
              gradient->surface_points[3 * c + j] -= 2 * r;
            }
          }
        }
      }
      cost[b] = e;
    }
  }

 private:
  bool to_sphere_surface_;
  double gap_;
  std::vector<double> radii_;
};

}  // namespace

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
