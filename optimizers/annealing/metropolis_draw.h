// The uniform number of the Metropolis test of step t, pose b: the same bits on the CPU and
// on the GPU (annealing.cc and annealing_cuda.cu both call it).
//
// It is Rng(mix_seed(mix_seed(seed ^ 0xA5A5A5A5, t), b)).uniform() of dexwrench/random.h,
// the first draw of a freshly seeded std::mt19937_64, computed without the engine: the first
// output only needs words 0, 1 and 156 of the seeded state, so it costs 156 multiplications
// instead of seeding and twisting 312 words (about 2.4 us a draw here; a batch of thousands
// of poses drew for milliseconds a step). annealing_test.cc checks it against Rng bit for bit.
#pragma once

#include <cmath>
#include <cstdint>

#include "dexwrench/math.h"
#include "dexwrench/random.h"

namespace dexwrench {

// The first output of std::mt19937_64 seeded with `seed` (C++ [rand.eng.mers]: w 64, n 312,
// m 156, r 31; seeding x_i = f (x_{i-1} xor (x_{i-1} >> 62)) + i).
DW_HD std::uint64_t mt19937_64_first(std::uint64_t seed) {
  constexpr std::uint64_t kF = 6364136223846793005ull;
  std::uint64_t x0 = seed, x1 = 0, x = seed;
  for (std::uint64_t i = 1; i <= 156; ++i) {
    x = kF * (x ^ (x >> 62)) + i;
    if (i == 1) x1 = x;
  }
  const std::uint64_t upper = ~0ull << 31, lower = ~upper;  // r = 31 low bits
  const std::uint64_t y = (x0 & upper) | (x1 & lower);
  std::uint64_t z = x ^ (y >> 1) ^ ((y & 1) ? 0xB5026F5AA96619E9ull : 0ull);
  z ^= (z >> 29) & 0x5555555555555555ull;
  z ^= (z << 17) & 0x71D67FFFEDA60000ull;
  z ^= (z << 37) & 0xFFF7EEE000000000ull;
  z ^= z >> 43;
  return z;
}

// Uniform in [0, 1) for the Metropolis test of step t and pose b.
DW_HD double metropolis_uniform(std::uint64_t seed, std::int64_t t, std::int64_t b) {
  const std::uint64_t s = mix_seed(mix_seed(seed ^ 0xA5A5A5A5ull, static_cast<std::uint64_t>(t)), static_cast<std::uint64_t>(b));
  return static_cast<double>(mt19937_64_first(s) >> 11) * 0x1.0p-53;
}

// The Metropolis test: a finite new cost is accepted when it is no higher, or when
// u < exp((cost - new_cost) / temperature) at a positive temperature.
DW_HD bool metropolis_accepts(double cost, double new_cost, double temperature, double u) {
  return std::isfinite(new_cost) &&
         (new_cost <= cost || (temperature > 0 && u < std::exp((cost - new_cost) / temperature)));
}

}  // namespace dexwrench
