// The energies' random states as one Resampling (optimizer.h), for SynthesisProblem and
// CudaSynthesisProblem: proposes and settles every part together, in the energies' order.
#pragma once

#include <cstdint>
#include <vector>

#include "dexwrench/optimizer.h"

namespace dexwrench {

class CompositeResampling final : public Resampling {
 public:
  void add(Resampling* part) {
    if (part) parts_.push_back(part);
  }
  // This composite, or null when no part was added (the cost is a function of q alone).
  Resampling* or_null() { return parts_.empty() ? nullptr : this; }

  void propose(std::uint64_t seed, std::int64_t batch) override {
    for (Resampling* part : parts_) part->propose(seed, batch);
  }
  void settle(const unsigned char* keep, std::int64_t batch) override {
    for (Resampling* part : parts_) part->settle(keep, batch);
  }

 private:
  std::vector<Resampling*> parts_;
};

}  // namespace dexwrench
