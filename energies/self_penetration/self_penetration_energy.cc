// energy.self_penetration: keeps the hand's own links apart.
#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dexwrench/energy.h"
#include "dexwrench/error.h"
#include "dexwrench/registry.h"
#include "self_penetration_kernels.cuh"

namespace dexwrench {
namespace {

class SelfPenetrationEnergy final : public Energy {
 public:
  double sphere_distance_horizon() const override { return 0; }  // reads no sphere distance
  // The sphere pairs that may collide: different links, the link pair not ignored.
  void prepare(const SynthesisSetup& setup) override {
    const HandModel& hand = setup.hand;
    std::set<std::pair<int, int>> ignored;
    for (const auto& pair : hand.ignore_pairs) ignored.insert({std::min(pair[0], pair[1]), std::max(pair[0], pair[1])});
    first_.clear();
    second_.clear();
    reach_.clear();
    spheres_ = static_cast<int>(hand.spheres.size());
    for (std::size_t i = 0; i < hand.spheres.size(); ++i)
      for (std::size_t j = i + 1; j < hand.spheres.size(); ++j) {
        const int a = hand.spheres[i].link, b = hand.spheres[j].link;
        if (a == b || ignored.count({std::min(a, b), std::max(a, b)})) continue;
        const double buffer = (a < static_cast<int>(hand.self_collision_buffer.size()) ? hand.self_collision_buffer[a] : 0) +
                              (b < static_cast<int>(hand.self_collision_buffer.size()) ? hand.self_collision_buffer[b] : 0);
        first_.push_back(static_cast<int>(i));
        second_.push_back(static_cast<int>(j));
        reach_.push_back(hand.spheres[i].radius + hand.spheres[j].radius + buffer);
      }
  }

  // sum over pairs of max(0, r_i + r_j + buffers - |c_i - c_j|), metres.
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override {
    const int S = poses.spheres;
    const int P = static_cast<int>(reach_.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < poses.batch; ++b) {
      if (!poses.is_active(b)) continue;
      cost[b] = self_penetration::pose_cost(P, first_.data(), second_.data(), reach_.data(),
                                            poses.sphere_centres + 3 * S * b,
                                            gradient ? gradient->sphere_centres + 3 * S * b : nullptr);
    }
  }

  // The pairs on the device, with each sphere's pair list (CSR) for the gradient.
  bool prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) override {
    (void)setup, (void)max_batch;
#ifndef DEXWRENCH_WITH_CUDA
    return false;
#else
    const int P = static_cast<int>(reach_.size());
    std::vector<int> offsets(spheres_ + 1, 0), entries(2 * P);
    for (int k = 0; k < P; ++k) {
      ++offsets[first_[k] + 1];
      ++offsets[second_[k] + 1];
    }
    for (int s = 0; s < spheres_; ++s) offsets[s + 1] += offsets[s];
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (int k = 0; k < P; ++k) {  // pairs in order within each sphere's list
      entries[fill[first_[k]]++] = ~k;
      entries[fill[second_[k]]++] = k;
    }
    const std::vector<float> reach(reach_.begin(), reach_.end());
    first_device_.upload(first_);
    second_device_.upload(second_);
    reach_device_.upload(reach);
    offsets_device_.upload(offsets);
    entries_device_.upload(entries);
    return true;
#endif
  }

  void evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                     void* stream) const override {
    require(poses.spheres == spheres_, "energy.self_penetration: prepared for " + std::to_string(spheres_) +
                                           " spheres, evaluated with " + std::to_string(poses.spheres));
    self_penetration::CudaArgs a;
    a.batch = poses.batch;
    a.spheres = spheres_;
    a.pairs = static_cast<int>(reach_.size());
    a.first = first_device_.data();
    a.second = second_device_.data();
    a.reach = reach_device_.data();
    a.pair_offsets = offsets_device_.data();
    a.sphere_pairs = entries_device_.data();
    a.centres = poses.sphere_centres;
    a.cost = cost;
    a.gc = gradient ? gradient->sphere_centres : nullptr;
    self_penetration::launch_cuda(a, stream);
  }

 private:
  int spheres_ = 0;
  std::vector<int> first_, second_;  // [P] the pairs (first < second)
  std::vector<double> reach_;        // [P]
  DeviceArray<int> first_device_, second_device_, offsets_device_, entries_device_;
  DeviceArray<float> reach_device_;
};

}  // namespace

#ifndef DEXWRENCH_WITH_CUDA
void self_penetration::launch_cuda(const CudaArgs&, void*) {
  throw Error("energy.self_penetration: built without CUDA");
}
#endif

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
