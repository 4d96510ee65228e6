// DexGraspNet's energies: the per-pose costs and partial derivatives, shared by the CPU loops
// (dexgraspnet_energies.cc, double) and the CUDA kernels (dexgraspnet_cuda.cu, float), plus
// the CUDA launchers' interface. Host-compilable: no CUDA syntax here.
#pragma once

#include <cstdint>

#include "dexwrench/math.h"
#include "force_closure.h"

namespace dexwrench::dgn {

// E_fc + w E_dis of one pose's k contacts: points x [k][3], inward unit normals n [k][3],
// signed distances d [k]; with g non-null, g [k][3] is overwritten with dE/dx_i (normals
// held fixed, and d|d|/dx = -sign(d) n), plus, with dnormal_dx [k][9] non-null (the
// normal_gradient option), dE_fc/dn_i = 2 F + 2 x_i x tau chained through dn/dx.
template <class T>
DW_HD T contact_cost(int k, T distance_weight, const T* x, const T* n, const T* d, const T* dnormal_dx, T* g) {
  using V = Vec3<T>;
  T distance = T(0);
  for (int i = 0; i < k; ++i) distance += d[i] < T(0) ? -d[i] : d[i];
  const T cost = force_closure(k, x, n, g) + distance_weight * distance;
  if (!g) return cost;
  V force{T(0), T(0), T(0)}, torque{T(0), T(0), T(0)};
  if (dnormal_dx)
    for (int i = 0; i < k; ++i) {
      force = force + load3(n + 3 * i);
      torque = torque + cross(load3(n + 3 * i), load3(x + 3 * i));
    }
  for (int i = 0; i < k; ++i) {
    const T sign = d[i] > T(0) ? T(1) : (d[i] < T(0) ? T(-1) : T(0));
    T* to = g + 3 * i;
    for (int c = 0; c < 3; ++c) to[c] -= distance_weight * sign * n[3 * i + c];
    if (!dnormal_dx) continue;
    const V gn = T(2) * force + T(2) * cross(load3(x + 3 * i), torque);
    const T* J = dnormal_dx + 9 * i;
    for (int c = 0; c < 3; ++c) to[c] += J[c] * gn.x + J[3 + c] * gn.y + J[6 + c] * gn.z;
  }
  return cost;
}

// The deepest of the S spheres (centres c [S][3], radii [S]) that sample p is in: its index
// (-1: in none) and depth r - |p - c| (the first of equal depths).
template <class T>
DW_HD int deepest_sphere(int S, const T* radii, const T* c, const Vec3<T>& p, T& depth) {
  T deepest = T(0);
  int which = -1;
  for (int s = 0; s < S; ++s) {
    const T d = radii[s] - norm(p - load3(c + 3 * s));
    if (d > deepest) deepest = d, which = s;
  }
  depth = deepest;
  return which;
}

// to [3] += d(r - |p - c|)/dc = (p - c) / |p - c| (nothing at the centre). The product goes
// straight into the sum, so that compilers fuse them as they did before this was a function.
template <class T>
DW_HD void add_depth_gradient(const Vec3<T>& p, const Vec3<T>& c, T* to) {
  const Vec3<T> d = p - c;
  const T len = norm(d);
  if (len > T(1e-12)) add3(to, (T(1) / len) * d);
}

// The box around S spheres.
template <class T>
DW_HD void spheres_box(int S, const T* radii, const T* c, Vec3<T>& lo, Vec3<T>& hi) {
  const T big = T(1e30);
  lo = {big, big, big}, hi = {-big, -big, -big};
  for (int s = 0; s < S; ++s) {
    const T r = radii[s];
    lo = {min_of(lo.x, c[3 * s] - r), min_of(lo.y, c[3 * s + 1] - r), min_of(lo.z, c[3 * s + 2] - r)};
    hi = {max_of(hi.x, c[3 * s] + r), max_of(hi.y, c[3 * s + 1] + r), max_of(hi.z, c[3 * s + 2] + r)};
  }
}

template <class T>
DW_HD bool outside_box(const Vec3<T>& p, const Vec3<T>& lo, const Vec3<T>& hi) {
  return p.x < lo.x || p.y < lo.y || p.z < lo.z || p.x > hi.x || p.y > hi.y || p.z > hi.z;
}

// E_pen of one pose: the summed depth of the N object surface samples p [N][3] inside the
// hand (each the deepest of the S spheres, centres c [S][3], radii [S], that it is in); adds
// d/dc of the deepest sphere into gc [S][3] when non-null. (The CUDA kernel splits the same
// sum over a block's threads.)
template <class T>
DW_HD T surface_penetration_cost(int S, int N, const T* samples, const T* radii, const T* c, T* gc) {
  using V = Vec3<T>;
  V lo, hi;  // samples outside the spheres' box are inside none
  spheres_box(S, radii, c, lo, hi);
  T total = T(0);
  for (int j = 0; j < N; ++j) {
    const V p = load3(samples + 3 * j);
    if (outside_box(p, lo, hi)) continue;
    T depth;
    const int which = deepest_sphere(S, radii, c, p, depth);
    if (which < 0) continue;
    total += depth;
    if (gc) add_depth_gradient(p, load3(c + 3 * which), gc + 3 * which);
  }
  return total;
}

// E_spen of one pose, the pairs of keypoints k [K][3] on different rigid bodies (body [K]; null:
// each keypoint its own): sum over ordered pairs of max(0, threshold - |k_i - k_j|); adds dE/dk
// into dk [K][3] when non-null. Pairs on one body keep their distance at every pose: the energy
// adds their part as a constant (KeypointSelfPenetrationEnergy::prepare).
template <class T>
DW_HD T self_penetration_cost(int K, T threshold, const int* body, const T* k, T* dk) {
  using V = Vec3<T>;
  T total = T(0);
  for (int i = 0; i < K; ++i)
    for (int j = i + 1; j < K; ++j) {
      if (body && body[i] == body[j]) continue;
      const V d = load3(k + 3 * i) - load3(k + 3 * j);
      const T len = norm(d);
      // Coincident points are one point (DexGraspNet: distances below 1e-6 count as 1e6).
      if (len < T(1e-6) || len >= threshold) continue;
      total += T(2) * (threshold - len);  // the pair (i, j) and the pair (j, i)
      if (dk) {
        const V g = (T(-2) / len) * d;
        add3(dk + 3 * i, g);
        add3(dk + 3 * j, T(-1) * g);
      }
    }
  return total;
}

// ---- the CUDA launchers (dexgraspnet_cuda.cu; device pointers; each queues one kernel on
// `stream`, a cudaStream_t, and throws Error if the launch fails or the build has no CUDA) --

// out [B][k][3] = points [B][C][3] at each pose's indices [B][k].
void launch_gather(std::int64_t B, int C, int k, const float* points, const int* indices, float* out, void* stream);

struct ContactArgs {
  std::int64_t batch = 0;  // B
  int candidates = 0;      // C
  int contacts = 0;        // k
  float distance_weight = 0;
  const int* indices = nullptr;      // [B][k]
  const float* x = nullptr;          // [B][k][3]
  const float* normal = nullptr;     // [B][k][3]
  const float* distance = nullptr;   // [B][k]
  const float* dnormal_dx = nullptr; // [B][k][9] or null (normals held fixed)
  float* cost = nullptr;             // [B], overwritten
  float* g = nullptr;                // [B][k][3] scratch, or null: no gradient
  float* d_points = nullptr;         // [B][C][3]: dE/dx added at the indices (with g)
};
void launch_contact(const ContactArgs& args, void* stream);

// Row b reads the samples of its pose's object: pose b % poses, object pose_object[pose],
// samples [offsets[object], offsets[object + 1]) of points.
struct SurfacePenetrationArgs {
  std::int64_t batch = 0;  // B
  int spheres = 0;         // S
  std::int64_t poses = 1;  // P
  const int* pose_object = nullptr;  // [P]
  const int* offsets = nullptr;      // [objects + 1]
  const float* points = nullptr;   // [offsets[objects]][3] object frame
  const float* radii = nullptr;    // [S]
  const float* centres = nullptr;  // [B][S][3]
  float* cost = nullptr;           // [B], overwritten
  float* gc = nullptr;             // [B][S][3] or null: added
};
// One block per pose, the spheres in shared memory: at most kMaxPenetrationSpheres of them
// (prepare_cuda declines more).
inline constexpr int kMaxPenetrationSpheres = 1400;
void launch_surface_penetration(const SurfacePenetrationArgs& args, void* stream);

// cost [B] (overwritten: constant + the pairs on different bodies [K]) of keypoints [B][K][3];
// d_points [B][K][3] (or null) added.
void launch_self_penetration(std::int64_t B, int K, float threshold, float constant, const int* body,
                             const float* points, float* cost, float* d_points, void* stream);

// y [n] += x [n].
void launch_add(float* y, const float* x, std::int64_t n, void* stream);

}  // namespace dexwrench::dgn
