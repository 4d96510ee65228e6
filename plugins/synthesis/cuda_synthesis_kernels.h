// Launchers of the composer's kernels (cuda_synthesis_kernels.cu): the weighted sum of
// the energies and the chain rule through the object queries. Device pointers; each
// only queues work on `stream`. Builds without CUDA get stubs that throw.
#pragma once

#include <cstdint>

namespace dexwrench::synthesis_cuda {

// cost[b] = (first ? 0 : cost[b]) + weight * energy[b]; record[b] = energy[b].
void weighted_cost(float* cost, const float* energy, float weight, bool first, float* record,
                   std::int64_t N, void* stream);
// to[i] += weight * from[i].
void axpy(float* to, const float* from, float weight, std::int64_t count, void* stream);
// d_contacts = gx - gd n + dp/dx^T gp + dn/dx^T gn, per contact point (count = N m).
void chain_contacts(const float* gx, const float* gp, const float* gn, const float* gd,
                    const float* normal, const float* dclosest, const float* dnormal,
                    float* d_contacts, std::int64_t count, void* stream);
// d_spheres = gc + gcd * grad d, per sphere (count = N S).
void chain_spheres(const float* gc, const float* gcd, const float* distance_gradient,
                   float* d_spheres, std::int64_t count, void* stream);

}  // namespace dexwrench::synthesis_cuda
