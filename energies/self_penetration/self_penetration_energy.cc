// energy.self_penetration: keeps the hand's own links apart.
#include <cmath>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "dexwrench/energy.h"
#include "dexwrench/registry.h"

namespace dexwrench {
namespace {

class SelfPenetrationEnergy final : public Energy {
 public:
  // The sphere pairs that may collide: different links, the link pair not ignored.
  void prepare(const SynthesisSetup& setup) override {
    const HandModel& hand = setup.hand;
    std::set<std::pair<int, int>> ignored;
    for (const auto& pair : hand.ignore_pairs) ignored.insert({std::min(pair[0], pair[1]), std::max(pair[0], pair[1])});
    pairs_.clear();
    reach_.clear();
    for (std::size_t i = 0; i < hand.spheres.size(); ++i)
      for (std::size_t j = i + 1; j < hand.spheres.size(); ++j) {
        const int a = hand.spheres[i].link, b = hand.spheres[j].link;
        if (a == b || ignored.count({std::min(a, b), std::max(a, b)})) continue;
        const double buffer = (a < static_cast<int>(hand.self_collision_buffer.size()) ? hand.self_collision_buffer[a] : 0) +
                              (b < static_cast<int>(hand.self_collision_buffer.size()) ? hand.self_collision_buffer[b] : 0);
        pairs_.push_back({static_cast<int>(i), static_cast<int>(j)});
        reach_.push_back(hand.spheres[i].radius + hand.spheres[j].radius + buffer);
      }
  }

  // sum over pairs of max(0, r_i + r_j + buffers - |c_i - c_j|), metres.
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override {
    const int S = poses.spheres;
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      const double* c = poses.sphere_centres + 3 * S * b;
      double e = 0;
      for (std::size_t k = 0; k < pairs_.size(); ++k) {
        const double* ci = c + 3 * pairs_[k].first;
        const double* cj = c + 3 * pairs_[k].second;
        const double d[3] = {ci[0] - cj[0], ci[1] - cj[1], ci[2] - cj[2]};
        const double len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (len2 >= reach_[k] * reach_[k]) continue;
        const double len = std::sqrt(len2);
        e += reach_[k] - len;
        if (gradient && len > 1e-12) {
          double* gi = gradient->sphere_centres + 3 * (S * b + pairs_[k].first);
          double* gj = gradient->sphere_centres + 3 * (S * b + pairs_[k].second);
          for (int x = 0; x < 3; ++x) {
            gi[x] -= d[x] / len;
            gj[x] += d[x] / len;
          }
        }
      }
      cost[b] = e;
    }
  }

 private:
  std::vector<std::pair<int, int>> pairs_;
  std::vector<double> reach_;
};

}  // namespace

namespace plugins {

void register_energy_self_penetration(Registry& registry) {
  registry.add<Energy>(
      {"energy.self_penetration",
       "self-penetration of the hand: sum over sphere pairs of max(0, r_i + r_j + buffers - |c_i - c_j|), metres",
       {},
       [](const Config&) { return std::make_unique<SelfPenetrationEnergy>(); }});
}

}  // namespace plugins
}  // namespace dexwrench
