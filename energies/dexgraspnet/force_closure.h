// DexGraspNet's force-closure residual (energy.py, E_fc) for one pose: with unit normals n_i
// at contact points x_i, v = sum_i [n_i ; n_i x x_i] and E_fc = |v|^2 (torques about the
// object-frame origin). Its gradient with respect to the points, normals held fixed.
// Shared by the CPU (double) and the CUDA kernels (float, dexgraspnet_cuda.cu).
#pragma once

#include "dexwrench/math.h"

namespace dexwrench::dgn {

template <class T>
struct Same {
  using type = T;
};

// x, n [k][3]; gx [k][3] (nullable) is overwritten with dE_fc/dx.
template <class T>
DW_HD T force_closure(int k, const T* x, const T* n, typename Same<T>::type* gx) {
  using V = Vec3<T>;
  V force{T(0), T(0), T(0)}, torque{T(0), T(0), T(0)};
  for (int i = 0; i < k; ++i) {
    force = force + load3(n + 3 * i);
    torque = torque + cross(load3(n + 3 * i), load3(x + 3 * i));
  }
  if (gx)  // d|tau|^2/dx_i = 2 [n_i]x^T tau = 2 tau x n_i
    for (int i = 0; i < k; ++i) store3(gx + 3 * i, T(2) * cross(torque, load3(n + 3 * i)));
  return dot(force, force) + dot(torque, torque);
}

}  // namespace dexwrench::dgn
