// The task energies' arithmetic shared by the CPU loops (task_energy.cc, double) and the
// CUDA kernels (task_energy_cuda.cu, float): contact position normalization and its
// chain rule (the same operations, in the same order, as normalization_of /
// apply_normalization / normalization_vjp of gws.h, so the CPU results do not change),
// and the per-direction terms of Eq. 9 and Ablation 1. Host-compilable: no CUDA syntax.
#pragma once

#include <cmath>
#include <cstdint>

#include "dexwrench/contact_model.h"
#include "dexwrench/math.h"

namespace dexwrench::task_terms {

// The frame p' = (p - center) / scale of m contacts p [m][3] (m >= 1): the mean and the
// mean distance to it (1 when that vanishes); the identity when `normalize` is false.
template <class T>
DW_HD void normalization_frame(const T* p, int m, bool normalize, T* center, T& scale) {
  center[0] = center[1] = center[2] = T(0);
  scale = T(1);
  if (!normalize) return;
  for (int i = 0; i < m; ++i)
    for (int c = 0; c < 3; ++c) center[c] += p[3 * i + c] / T(m);
  T spread = T(0);
  for (int i = 0; i < m; ++i) {
    T d2 = T(0);
    for (int c = 0; c < 3; ++c) d2 += (p[3 * i + c] - center[c]) * (p[3 * i + c] - center[c]);
    spread += std::sqrt(d2) / T(m);
  }
  scale = spread > T(1e-12) ? spread : T(1);
}

// out [m][3] = (p - center) / scale.
template <class T>
DW_HD void apply_normalization(const T* center, T scale, const T* p, int m, T* out) {
  for (int i = 0; i < m; ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = (p[3 * i + c] - center[c]) / scale;
}

// Chain rule through the normalization: adds dE/dp [m][3] into g_out given g = dE/dp'
// [m][3], for the contacts p [m][3] (m >= 1). Two passes over the contacts instead of
// a scratch array, so that it runs in one GPU thread.
template <class T>
DW_HD void add_normalization_vjp(const T* p, int m, bool normalize, const T* g, T* g_out) {
  if (!normalize) {
    for (int i = 0; i < 3 * m; ++i) g_out[i] += g[i];
    return;
  }
  // p'_i = r_i / d with r_i = p_i - mean, d = mean_i |r_i|.
  T center[3], d;
  normalization_frame(p, m, true, center, d);
  T mean_g[3] = {T(0), T(0), T(0)}, mean_rhat[3] = {T(0), T(0), T(0)}, g_dot_r = T(0);
  for (int i = 0; i < m; ++i) {
    T r[3], len = T(0);
    for (int c = 0; c < 3; ++c) {
      r[c] = p[3 * i + c] - center[c];
      len += r[c] * r[c];
      mean_g[c] += g[3 * i + c] / T(m);
      g_dot_r += g[3 * i + c] * r[c];
    }
    len = std::sqrt(len);
    for (int c = 0; c < 3; ++c) mean_rhat[c] += (len > T(0) ? r[c] / len : T(0)) / T(m);
  }
  // dE/dp_j = (g_j - mean g)/d - (sum_i g_i.r_i)/d^2 * (rhat_j - mean rhat)/m
  for (int j = 0; j < m; ++j) {
    T r[3], len = T(0);
    for (int c = 0; c < 3; ++c) {
      r[c] = p[3 * j + c] - center[c];
      len += r[c] * r[c];
    }
    len = std::sqrt(len);
    for (int c = 0; c < 3; ++c) {
      const T rhat = len > T(0) ? r[c] / len : T(0);
      g_out[3 * j + c] += (g[3 * j + c] - mean_g[c]) / d - g_dot_r / (d * d) * (rhat - mean_rhat[c]) / T(m);
    }
  }
}

// Direction k of one pose: w, t [6][K] (the pose's GWS support points and the TWS
// targets). Adds the term into `energy`: -cos(t_k, w_k) (0 for a zero w_k) or
// |w_k - t_k|^2. When gw [6][K] is non-null, writes dE/dw_k into its column k.
template <class T>
DW_HD void add_direction(bool cosine, const T* w, const T* t, std::int64_t K, std::int64_t k, T& energy,
                         T* gw) {
  T wk[6], tk[6], len2 = T(0), tw = T(0);
  for (int j = 0; j < 6; ++j) {
    wk[j] = w[j * K + k];
    tk[j] = t[j * K + k];
    len2 += wk[j] * wk[j];
    tw += tk[j] * wk[j];
  }
  if (cosine) {
    // -cos(angle(t, w)); the zero vector contributes 0 and no gradient.
    if (len2 < T(1e-24)) {
      if (gw)
        for (int j = 0; j < 6; ++j) gw[j * K + k] = T(0);
      return;
    }
    const T len = std::sqrt(len2), c = tw / len;
    energy -= c;
    if (gw)
      for (int j = 0; j < 6; ++j) gw[j * K + k] = -(tk[j] - c * wk[j] / len) / len;
  } else {
    for (int j = 0; j < 6; ++j) {
      energy += (wk[j] - tk[j]) * (wk[j] - tk[j]);
      if (gw) gw[j * K + k] = T(2) * (wk[j] - tk[j]);
    }
  }
}

// One evaluation on the device (device pointers; scratch sized in prepare_cuda).
struct CudaArgs {
  bool cosine = true;
  bool normalize = true;
  bool gradient = false;   // write gw (launch_cost); grad_p, grad_n are then non-null
  std::int64_t batch = 0;  // B
  int m = 0;
  std::int64_t K = 0;
  const float* surface_points = nullptr;   // [B][m][3] p, object frame
  const float* surface_normals = nullptr;  // [B][m][3] n
  const float* u = nullptr;                // [6][K] directions
  const float* targets = nullptr;          // [6][K] s_Wt(u_k)
  float* p = nullptr;                      // [B][m][3] scratch: normalized p
  float* w = nullptr;                      // [B][6][K] scratch: s_W(u_k)
  float* gw = nullptr;                     // [B][6][K] scratch: dE/dw
  float* gp = nullptr;                     // [B][m][3] scratch: dE/dp' (normalized frame)
  float* gn = nullptr;                     // [B][m][3] scratch: dE/dn
  float* cost = nullptr;                   // [B], overwritten
  float* grad_p = nullptr;                 // [B][m][3] or null: dE/dp added
  float* grad_n = nullptr;                 // [B][m][3] or null: dE/dn added (with grad_p)
};

// The launchers (task_energy_cuda.cu), each queued on `stream` (a cudaStream_t); they
// throw Error if a launch fails or the build has no CUDA.
// p = normalized surface points: one thread per pose.
void launch_normalize(const CudaArgs& args, void* stream);
// cost [B] from w and, when args.gradient, gw: one warp per pose.
void launch_cost(const CudaArgs& args, void* stream);
// grad_p += normalization VJP of gp, grad_n += gn: one thread per pose.
void launch_backward(const CudaArgs& args, void* stream);

}  // namespace dexwrench::task_terms
